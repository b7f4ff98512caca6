# Until the io module is registered in lib/CMakeLists.txt the CLI cannot link (being written now).
if(TARGET subdivkit::io)
  add_subdirectory(subdivkit)
endif()
