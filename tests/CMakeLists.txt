include(GoogleTest)

# Every test has a time limit, so that a broken physics change fails instead of hanging the
# suite: a unit test takes well under a second and a validation test at most ~10 s on two cores
# here, so 60 s and 120 s are several times what a slow machine needs. Sanitizer builds run
# 5-20x slower and get SPHLAB_TEST_TIMEOUT_SCALE (default 10 there).
if(SPHLAB_SANITIZE)
  set(default_timeout_scale 10)
else()
  set(default_timeout_scale 1)
endif()
set(SPHLAB_TEST_TIMEOUT_SCALE ${default_timeout_scale} CACHE STRING
    "Factor on the tests' time limits (slow or instrumented builds)")
set(sphlab_timeout_unit 60)
set(sphlab_timeout_validation 120)
# A robustness test runs the program up to a dozen times, each refused in well under a second
# or a tiny run of a few seconds.
set(sphlab_timeout_robustness 120)

# sphlab_test(NAME LABEL <unit|validation|robustness> SOURCES ... LIBS ...)
# One GoogleTest binary per area; every test in it carries the label, so `ctest -L unit` picks tiers.
function(sphlab_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  math(EXPR timeout "${sphlab_timeout_${T_LABEL}} * ${SPHLAB_TEST_TIMEOUT_SCALE}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${timeout}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(app)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(validate)
add_subdirectory(io)
add_subdirectory(robustness)
add_subdirectory(analysis)
add_subdirectory(cluster)
