// Placeholder translation unit until the eval library has sources.
namespace lb {}
