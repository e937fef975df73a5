# Compile options shared by every hvi target, applied through hvi_options (build tree only: a
# consumer of the installed libraries gets none of our warnings or sanitizer flags).
add_library(hvi_options INTERFACE)
target_compile_options(hvi_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion
                                                -Wno-missing-field-initializers)
if(HVI_WERROR)
  target_compile_options(hvi_options INTERFACE -Werror)
endif()
if(HVI_NATIVE)
  target_compile_options(hvi_options INTERFACE -march=native)
endif()
if(HVI_SANITIZE)
  target_compile_options(hvi_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(hvi_options INTERFACE -fsanitize=address,undefined)
endif()

# Programs that are not libraries (the command, tests, benchmarks, the Python module) include
# headers by their path from the source root, any of them.
add_library(hvi_source_root INTERFACE)
target_include_directories(hvi_source_root INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hvi_source_root INTERFACE hvi_options)

include(GNUInstallDirs)
set(HVI_INCLUDE_STAGE ${PROJECT_BINARY_DIR}/include)

# hvi_add_module(NAME [INTERFACE] SOURCES... HEADERS... DEPS... PRIVATE_DEPS...) defines the
# library hvi_NAME, its alias hvi::NAME and its installed, exported form hvi::NAME.
#
# Layering: a library sees only its own HEADERS and those of the libraries it depends on. Its
# headers are staged (symbolic links) in <build>/include/NAME/<path from the source root> and
# that directory is its only include path, so an include of a header from a library it does
# not depend on fails to compile, and CMake, not review, keeps the arrows pointing down
# (docs/sim-architecture.md). Installed, the headers go to <prefix>/include/hvi/<path>.
function(hvi_add_module name)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;HEADERS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(stage ${HVI_INCLUDE_STAGE}/${name})
  file(REMOVE_RECURSE ${stage})
  foreach(header ${ARG_HEADERS})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${header})
    get_filename_component(rel_dir ${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${stage}/${rel_dir})
    file(CREATE_LINK ${header} ${stage}/${rel} SYMBOLIC)
    install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hvi/${rel_dir})
  endforeach()
  if(ARG_INTERFACE)
    add_library(hvi_${name} INTERFACE)
    set(scope INTERFACE)
    target_link_libraries(hvi_${name} INTERFACE ${ARG_DEPS})
  else()
    add_library(hvi_${name} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
    target_link_libraries(hvi_${name} PUBLIC $<BUILD_INTERFACE:hvi_options> ${ARG_DEPS}
                          PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
  target_include_directories(hvi_${name} ${scope} $<BUILD_INTERFACE:${stage}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hvi>)
  add_library(hvi::${name} ALIAS hvi_${name})
  set_target_properties(hvi_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS hvi_${name} EXPORT hviTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# hvi_module_files(DIR OUT_SOURCES OUT_HEADERS [EXCLUDE name...]): the .cpp and .hpp files of a
# module folder (not recursive), less the named files.
function(hvi_module_files dir out_sources out_headers)
  cmake_parse_arguments(ARG "" "" "EXCLUDE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  file(GLOB headers CONFIGURE_DEPENDS ${dir}/*.hpp)
  foreach(name ${ARG_EXCLUDE})
    list(REMOVE_ITEM sources ${dir}/${name})
    list(REMOVE_ITEM headers ${dir}/${name})
  endforeach()
  set(${out_sources} ${sources} PARENT_SCOPE)
  set(${out_headers} ${headers} PARENT_SCOPE)
endfunction()
