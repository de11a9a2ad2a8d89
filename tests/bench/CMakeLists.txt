add_cropline_test(bench_models_tests SOURCES BenchModelsTest.cpp
                  LIBRARIES cropline_bench_models cropline::models)
