# Type support for the topic contract (usv.idl), generated at build time by fastddsgen.
# Nothing generated is committed; the output lives in the build tree under
# generated/usv/idl/ so that code includes "usv/idl/usv.h" and "usv/idl/usvPubSubTypes.h".

set(USV_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/usv.idl)
set(USV_IDL_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(USV_IDL_OUTPUT_DIR ${USV_IDL_INCLUDE_DIR}/usv/idl)
set(USV_IDL_GENERATED
  ${USV_IDL_OUTPUT_DIR}/usv.h
  ${USV_IDL_OUTPUT_DIR}/usv.cxx
  ${USV_IDL_OUTPUT_DIR}/usvPubSubTypes.h
  ${USV_IDL_OUTPUT_DIR}/usvPubSubTypes.cxx
)

add_custom_command(
  OUTPUT ${USV_IDL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${USV_IDL_OUTPUT_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${USV_IDL_OUTPUT_DIR} ${USV_IDL_FILE}
  DEPENDS ${USV_IDL_FILE}
  COMMENT "fastddsgen: generating type support from usv.idl"
  VERBATIM
)

# Generated code is not ours to fix: compile it without the project warnings, and expose
# its headers as SYSTEM so that our -Wconversion etc. stay quiet about them.
set(USV_IDL_SOURCES ${USV_IDL_OUTPUT_DIR}/usv.cxx ${USV_IDL_OUTPUT_DIR}/usvPubSubTypes.cxx)
set_source_files_properties(${USV_IDL_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")

add_library(usv_topics ${USV_IDL_GENERATED})
add_library(usv::topics ALIAS usv_topics)
target_include_directories(usv_topics SYSTEM PUBLIC ${USV_IDL_INCLUDE_DIR})
target_link_libraries(usv_topics PUBLIC fastrtps fastcdr)
