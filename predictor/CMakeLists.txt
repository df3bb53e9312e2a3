sigmaplan_add_library(sigmaplan_predictor
  SOURCES agent_model.cc unscented.cc ecut.cc kalman_filter.cc agent_tracker.cc distance_field.cc walls.cc
  DEPS Eigen3::Eigen)

sigmaplan_add_test(predictor_test
  SOURCES test/unscented_test.cc test/ecut_test.cc test/agent_model_test.cc
          test/kalman_filter_test.cc test/agent_tracker_test.cc test/distance_field_test.cc test/walls_test.cc
  DEPS sigmaplan_predictor)
