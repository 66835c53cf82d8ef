# Warning flags for our own targets only; third-party headers come in as SYSTEM includes.
add_library(pcan_warnings INTERFACE)
target_compile_options(pcan_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
