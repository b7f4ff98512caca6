# The pybind11 module `subdivkit`, built against Debian's /usr/bin/python3.
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
