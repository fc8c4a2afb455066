# The official game controller's side of the league protocols (docs/ssl_interop.md):
#   skuba_gc_proto  C++ code generated from proto/*.proto (wire-compatible copies of the
#                   ssl-game-controller definitions); Python modules in
#                   ${SKUBA_GC_PYTHON_DIR} (put it on PYTHONPATH, run with /usr/bin/python3)
#   skuba_gc        varint-delimited framing, descriptor I/O (also the radio bridge's),
#                   TCP client, UDP multicast, the Referee mapping both ways and its
#                   multicast adapters, the autoref client, skuba-referee's league link,
#                   the CI-mode client and the controller process
find_package(Protobuf REQUIRED)

set(gc_protos common geometry rcon rcon_autoref game_event referee_message tracked state change api ci)
set(proto_dir ${CMAKE_CURRENT_SOURCE_DIR}/proto)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gc_proto_files "")
set(gc_proto_sources "")
set(gc_proto_headers "")
set(gc_proto_python "")
foreach(p IN LISTS gc_protos)
  list(APPEND gc_proto_files ${proto_dir}/ssl_gc_${p}.proto)
  list(APPEND gc_proto_sources ${gen}/ssl_gc_${p}.pb.cc)
  list(APPEND gc_proto_headers ${gen}/ssl_gc_${p}.pb.h)
  list(APPEND gc_proto_python ${gen}/python/ssl_gc_${p}_pb2.py)
endforeach()
add_custom_command(
  OUTPUT ${gc_proto_sources} ${gc_proto_headers} ${gc_proto_python}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/python
  COMMAND protobuf::protoc -I ${proto_dir} --cpp_out=${gen} --python_out=${gen}/python ${gc_proto_files}
  DEPENDS ${gc_proto_files}
  COMMENT "protoc: game controller messages (C++, Python)"
  VERBATIM)
add_library(skuba_gc_proto STATIC ${gc_proto_sources})
target_include_directories(skuba_gc_proto SYSTEM PUBLIC ${gen})
target_link_libraries(skuba_gc_proto PUBLIC protobuf::libprotobuf)
target_compile_options(skuba_gc_proto PRIVATE -Wno-deprecated-declarations)
add_custom_target(skuba_gc_python ALL DEPENDS ${gc_proto_python})
set(SKUBA_GC_PYTHON_DIR ${gen}/python CACHE INTERNAL "")

add_library(skuba_gc STATIC
  delimited.cpp fd_io.cpp tcp_client.cpp udp_multicast.cpp
  referee_map.cpp game_event_map.cpp referee_multicast.cpp
  autoref_client.cpp ci_client.cpp gc_process.cpp referee_league.cpp)
target_include_directories(skuba_gc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_gc PUBLIC skuba_gc_proto skuba_common skuba_bus skuba_lcm_cpp)
target_compile_options(skuba_gc PRIVATE -Wall -Wextra -Werror)


add_executable(skuba-gc skuba_gc_main.cpp)
target_link_libraries(skuba-gc PRIVATE skuba_gc)
target_compile_options(skuba-gc PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-gc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(tests)
