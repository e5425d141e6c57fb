# The outcome measures a sweep reports (sim/analysis), on synthetic states with known answers.
sphlab_test(test_analysis LABEL unit
  SOURCES test_outcomes.cpp
  LIBS sphlab_analysis)
