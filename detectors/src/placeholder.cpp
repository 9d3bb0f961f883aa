// Placeholder translation unit until the detectors library has sources.
namespace lb {}
