# Robustness of the core at the extremes (issue 6): degenerate normals, grazing angles, extreme
# shininess, distances, attenuation and spot parameters, many lights, overflowing sums.
illum_add_test(extremes_test)
