# Random-scene stress test (float and double renders of seeded random scenes).
illum_add_test(stress_test)
