# Generates the C++ types with fastddsgen into the build tree, once, in one Java run.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(TRITONZ_IDL_FILES common pilot propulsion manipulation sensing vehicle video link health)
set(TRITONZ_IDL_FILES ${TRITONZ_IDL_FILES} PARENT_SCOPE)  # the recorder embeds them as schemas
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/generated/tritonz/msg")

set(idl_paths "")
set(gen_sources "")
foreach(name IN LISTS TRITONZ_IDL_FILES)
  list(APPEND idl_paths "${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl")
  list(APPEND gen_sources "${gen_dir}/${name}.cxx" "${gen_dir}/${name}PubSubTypes.cxx")
endforeach()

add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
  COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}" ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating TritonZ message types"
  VERBATIM)

add_library(tritonz_msgs STATIC ${gen_sources})
target_include_directories(tritonz_msgs SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(tritonz_msgs PUBLIC fastrtps fastcdr)
set_target_properties(tritonz_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
