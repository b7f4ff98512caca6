# Numerical stress checks, the stress command, clean interruption, and the bad-input corpus fed
# to the importer, the scene reader and the CLI.
subdivkit_test(stress_test SOURCES stress_test.cpp
               DEPS subdivkit::stress subdivkit::subdiv subdivkit::shapes)
