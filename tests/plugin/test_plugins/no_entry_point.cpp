// A shared library that is not a graspd plugin: it exports no graspd_plugin_descriptor.
extern "C" __attribute__((visibility("default"))) int graspd_something_else() {
  return 42;
}
