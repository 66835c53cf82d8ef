# One libFuzzer target per reader (STYLE.md section 7); tests/fuzz/run-all runs each for a bounded
# time on a seed corpus taken from tests/data.
foreach(target fuzz_ply fuzz_ptx fuzz_pcd fuzz_pts fuzz_xyz fuzz_las fuzz_e57 fuzz_pcf fuzz_pmf fuzz_labelling fuzz_camera fuzz_id_list fuzz_journal fuzz_label_list)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pcan_io pcan_build_flags)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_truth fuzz_truth.cpp)
target_link_libraries(fuzz_truth PRIVATE pcan_simulation pcan_io pcan_build_flags)
target_link_options(fuzz_truth PRIVATE -fsanitize=fuzzer)
