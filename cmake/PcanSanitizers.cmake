# ASan+UBSan for every target of the build tree when PCAN_SANITIZE is on (scripts/test builds a
# second tree, build/asan, this way and runs the I/O tests in it).
add_library(pcan_sanitizers INTERFACE)
if(PCAN_SANITIZE)
  target_compile_options(pcan_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(pcan_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(PCAN_TSAN)
  target_compile_options(pcan_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(pcan_sanitizers INTERFACE -fsanitize=thread)
endif()

# Fuzz builds (clang): coverage instrumentation everywhere plus ASan+UBSan; the fuzz targets
# themselves add -fsanitize=fuzzer for libFuzzer's main().
if(PCAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PCAN_FUZZ needs clang: configure with CXX=clang++")
  endif()
  target_compile_options(pcan_sanitizers INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(pcan_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# Every target of ours links this: warnings plus sanitizers when asked.
add_library(pcan_build_flags INTERFACE)
target_link_libraries(pcan_build_flags INTERFACE pcan_warnings pcan_sanitizers)
