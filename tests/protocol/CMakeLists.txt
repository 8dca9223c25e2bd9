# core/protocol: messages, sender ids, validation and the link model, without DDS.
foreach(name sender_id_test link_model_test validation_test host_layout_test)
  flip_add_test(NAME protocol_${name} SOURCES ${name}.cpp LIBS flip::protocol)
endforeach()
