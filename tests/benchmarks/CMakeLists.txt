add_executable(sigmaplan_bench mppi_bench.cc)
target_compile_options(sigmaplan_bench PRIVATE ${SIGMAPLAN_WARNINGS})
target_link_libraries(sigmaplan_bench PRIVATE sigmaplan_simulator sigmaplan_config
                      benchmark::benchmark)
target_compile_definitions(sigmaplan_bench PRIVATE SIGMAPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
