# DDS-Security artefacts of a run: the governance and permissions documents (pure text), the
# layout of <run>/security/, the run's CA, identities and signed documents made with the openssl
# CLI, and the identity tag Fast DDS's PKI-DH derives from a certificate (libcrypto). No Fast DDS:
# core/transport takes the files through transport::SecurityConfig.
find_package(OpenSSL REQUIRED)

add_library(flip_security STATIC
  src/documents.cpp
  src/identity_tag.cpp
  src/run_pki.cpp
  src/security_dir.cpp)
add_library(flip::security ALIAS flip_security)
target_include_directories(flip_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flip_security
  PUBLIC flip::protocol flip::common
  PRIVATE OpenSSL::Crypto flip_warnings)
set_target_properties(flip_security PROPERTIES POSITION_INDEPENDENT_CODE ON)
