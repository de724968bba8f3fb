# ctest inline_probe: cmake -DNM=<nm> -DOBJECTS=<inline_probe's objects> -P check_inline.cmake
# Fails when the probe's kernels are missing (nothing checked) or when one of the lane
# operations marked ILLUM_ALWAYS_INLINE has an out-of-line copy in the object.
execute_process(COMMAND ${NM} -C ${OBJECTS} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${OBJECTS}")
endif()
string(REGEX MATCHALL "probe::shade<" kernels "${symbols}")
list(LENGTH kernels kernel_count)
if(kernel_count LESS 3)
  message(FATAL_ERROR "the probe's three kernels are not in the object (found ${kernel_count})")
endif()
set(lane_operations
    "scalar_traits<[^\n]*>::(select|max|min|abs|sqrt|positive_part|any|all)\\("
    "ieee_access<[^\n]*>::(to_bits|from_bits|fma)\\("
    "fast_pow_math::(pow|log2)<" "poly_step<" "unit_clamp<" "safe_normalize<" "scaled_normalize<" "dot3<"
    "::half_vector<" "::specular_from_half<" "::specular_term<" "::incident<"
    # the shader's specular term (a lambda in accumulate_light): out of line, the fast pow's
    # chain of one light could not overlap the next light's (docs/kernels.md)
    "::accumulate_light<[^\n]*::\\{lambda\\(\\)")
set(out_of_line "")
foreach(op ${lane_operations})
  string(REGEX MATCHALL "[^\n]*${op}[^\n]*" found "${symbols}")
  list(APPEND out_of_line ${found})
endforeach()
if(out_of_line)
  string(REPLACE ";" "\n" listed "${out_of_line}")
  message(FATAL_ERROR "lane operations emitted out of line:\n${listed}")
endif()
message(STATUS "${kernel_count} probe kernels, no lane operation out of line")
