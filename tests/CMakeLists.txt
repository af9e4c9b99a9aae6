find_package(GTest REQUIRED)
include(GoogleTest)

function(granjam_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granjam_core GTest::gtest GTest::gtest_main granjam_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

granjam_test(test_contact_law unit unit/test_contact_law.cpp)
