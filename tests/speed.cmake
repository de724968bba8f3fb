# Execution policies (threads over tiles) and SIMD fragment batches: both compared with the
# sequential scalar reference.
illum_add_test(execution_test)
