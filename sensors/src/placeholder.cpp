// Placeholder translation unit until the sensors library has sources.
namespace lb {}
