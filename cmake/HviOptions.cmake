# Compile options shared by every hvi target, applied through hvi_options.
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
target_include_directories(hvi_options INTERFACE ${PROJECT_SOURCE_DIR})

# hvi_add_module(NAME SOURCES... DEPS...) defines hvi_NAME and its alias hvi::NAME.
function(hvi_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)  # a module whose sources are still to come
    set(ARG_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/hvi_${name}_empty.cpp)
    file(WRITE ${ARG_SOURCES} "namespace hvi { namespace ${name} {} }\n")
  endif()
  add_library(hvi_${name} STATIC ${ARG_SOURCES})
  add_library(hvi::${name} ALIAS hvi_${name})
  target_link_libraries(hvi_${name} PUBLIC hvi_options ${ARG_DEPS})
endfunction()
