// A shared library that is not a cipg plug-in: it lacks CIPG_PLUGIN's entry points (test_plugins.cc).
extern "C" int some_function() { return 1; }
