# Benchmarks are run by hand (tests/bench/README.md); CI only checks that they start and print JSON.
add_test(NAME bench_dem_smoke COMMAND $<TARGET_FILE:sgf-mc> bench dem --particles 300 --steps 200 --json)
set_tests_properties(bench_dem_smoke PROPERTIES LABELS "bench" PASS_REGULAR_EXPRESSION "particle_steps_per_s")
