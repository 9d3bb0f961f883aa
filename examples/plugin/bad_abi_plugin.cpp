// A test fixture, not an example: a plugin that reports a wrong ABI version, so that
// tests/e2e/plugin_test.cpp can check the loader refuses it.
#include <lb/detectors/plugin.hpp>

LB_PLUGIN_EXPORT int lb_plugin_abi_version() { return LB_PLUGIN_ABI_VERSION + 1000; }
LB_PLUGIN_EXPORT lb::Detector* lb_create_detector(const lb::DetectorParams*) { return nullptr; }
LB_PLUGIN_EXPORT void lb_destroy_detector(lb::Detector* detector) { delete detector; }
