# Analytic references and the validation report: unit tests with reasoned tolerances.
find_package(nlohmann_json 3.10 REQUIRED)  # to parse report.json independently of its reader
sphlab_test(test_validate_unit LABEL unit
  SOURCES
    test_analytic.cpp
    test_hydro_solutions.cpp
    test_lagrangian_1d.cpp
    test_shear_layer.cpp
    test_report.cpp
  LIBS sphlab_analytic sphlab_report nlohmann_json::nlohmann_json)

# The validation cases at test sizes, each shown to pass and to fail with a broken routine.
sphlab_test(test_validation_cases LABEL validation
  SOURCES test_validation_cases.cpp
  LIBS sphlab_validation nlohmann_json::nlohmann_json)
