# Accuracy harness (bench/peer.hpp): metrics, exact reference, and illum's renderer against it
# with derived error bounds. Does not use Mesa (runs under the sanitizers too).
illum_add_test(accuracy_test FRAMES)
target_include_directories(accuracy_test PRIVATE ${PROJECT_SOURCE_DIR}/bench)
