# Protocol buffers from Debian's protoc and libprotobuf (tools/setup-debian.sh installs them).
#
# skuba_proto_library(<name> PROTOS <files.proto> [DEPS <other skuba_proto_library targets>]
#                     [IMPORT_DIRS <dirs of imported .proto files>] [LIBS <their generated code>])
#   C++: a static library <name> with the generated *.pb.cc; include the headers by file
#        name ("ssl_vision_wrapper.pb.h").
#   Python: <name>_python generates *_pb2.py into the directory in the target property
#        SKUBA_PYTHON_DIR (and the cache variable <name>_PYTHON_DIR); put it on PYTHONPATH
#        of /usr/bin/python3, which sees Debian's python3-protobuf.
# Imports are by file name; each proto library's source directory is on protoc's path, and
# so are those of DEPS.
include_guard(GLOBAL)
find_package(Protobuf REQUIRED)
find_program(SKUBA_PROTOC protoc HINTS /usr/bin REQUIRED)

function(skuba_proto_library name)
  cmake_parse_arguments(A "" "" "PROTOS;DEPS;IMPORT_DIRS;LIBS" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}_gen)
  set(cpp_out ${out}/cpp)
  set(py_out ${out}/python)
  set(import_dirs -I ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(dir IN LISTS A_IMPORT_DIRS)
    list(APPEND import_dirs -I ${dir})
  endforeach()
  foreach(dep IN LISTS A_DEPS)
    get_target_property(dep_dir ${dep} SKUBA_PROTO_SOURCE_DIR)
    list(APPEND import_dirs -I ${dep_dir})
  endforeach()
  set(sources "")
  set(headers "")
  set(pys "")
  set(abs_protos "")
  foreach(p IN LISTS A_PROTOS)
    get_filename_component(abs ${p} ABSOLUTE)
    get_filename_component(stem ${p} NAME_WE)
    list(APPEND abs_protos ${abs})
    list(APPEND sources ${cpp_out}/${stem}.pb.cc)
    list(APPEND headers ${cpp_out}/${stem}.pb.h)
    list(APPEND pys ${py_out}/${stem}_pb2.py)
  endforeach()
  add_custom_command(
    OUTPUT ${sources} ${headers}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_out}
    COMMAND ${SKUBA_PROTOC} ${import_dirs} --cpp_out=${cpp_out} ${abs_protos}
    DEPENDS ${abs_protos}
    COMMENT "protoc (C++): ${name}"
    VERBATIM)
  add_custom_command(
    OUTPUT ${pys}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}
    COMMAND ${SKUBA_PROTOC} ${import_dirs} --python_out=${py_out} ${abs_protos}
    DEPENDS ${abs_protos}
    COMMENT "protoc (Python): ${name}"
    VERBATIM)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${cpp_out})
  target_link_libraries(${name} PUBLIC protobuf::libprotobuf ${A_DEPS} ${A_LIBS})
  set_target_properties(${name} PROPERTIES SKUBA_PROTO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
    POSITION_INDEPENDENT_CODE ON)
  add_custom_target(${name}_python ALL DEPENDS ${pys})
  set_target_properties(${name} PROPERTIES SKUBA_PYTHON_DIR ${py_out})
  set(${name}_PYTHON_DIR ${py_out} CACHE INTERNAL "")
endfunction()
