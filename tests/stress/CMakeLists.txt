# Numerical stress checks (the stress command's end-to-end tests are in tests/cli).
subdivkit_test(stress_test SOURCES stress_test.cpp
               DEPS subdivkit::stress subdivkit::subdiv subdivkit::shapes)
