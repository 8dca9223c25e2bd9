# core/security: the documents (pure), the run's PKI through the real openssl CLI, and secured
# Fast DDS participants on loopback (authentication, per-role permissions, identity tags).
flip_add_test(NAME security_documents_test SOURCES documents_test.cpp LIBS flip::security)
flip_add_test(NAME security_run_pki_test SOURCES run_pki_test.cpp
              LIBS flip::security flip::participant_setup TIMEOUT 60)
flip_add_test(NAME security_participant_test SOURCES secured_participant_test.cpp
              LIBS flip::security flip::participant_setup flip::transport flip::launch
              LABEL dds TIMEOUT 120)
