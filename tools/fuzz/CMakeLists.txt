# Sanitizer and fuzzing builds (tools/fuzz/README.md), included by the root CMakeLists.txt before
# the libraries so that the flags reach every target.
#   FLEXDYN_SANITIZE  everything under ASan and UBSan (g++ or clang): the test suite's run
#   FLEXDYN_FUZZ      the libraries instrumented for libFuzzer (clang), one fuzz_<stem> program per
#                     tools/fuzz/targets/<stem>.cpp; the flexdyn program and the tests are left out
#                     of the default build
if(FLEXDYN_SANITIZE AND FLEXDYN_FUZZ)
  message(FATAL_ERROR "FLEXDYN_SANITIZE and FLEXDYN_FUZZ are two builds: choose one")
endif()
# A sanitizer report stops the program (a finding), instead of printing and going on.
set(flexdyn_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer)

if(FLEXDYN_SANITIZE)
  add_compile_options(${flexdyn_sanitizers})
  add_link_options(${flexdyn_sanitizers})
endif()

if(FLEXDYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLEXDYN_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link ${flexdyn_sanitizers})
  add_link_options(${flexdyn_sanitizers})
  file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/fuzz/targets/*.cpp)
  add_custom_target(fuzz)
  foreach(src ${fuzz_srcs})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(fuzz_${stem} ${src})
    target_link_libraries(fuzz_${stem} PRIVATE flexdyn_solve) # defined below, resolved later
    target_link_options(fuzz_${stem} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz fuzz_${stem})
  endforeach()

  # Run at the end of the root CMakeLists.txt, once the program and the tests are defined.
  function(flexdyn_fuzz_exclude_others)
    get_directory_property(targets DIRECTORY ${CMAKE_SOURCE_DIR} BUILDSYSTEM_TARGETS)
    foreach(target ${targets})
      if(target STREQUAL "flexdyn" OR target MATCHES "^test_")
        set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL ON)
      endif()
    endforeach()
  endfunction()
  cmake_language(DEFER CALL flexdyn_fuzz_exclude_others)
endif()
