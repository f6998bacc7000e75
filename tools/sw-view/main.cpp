// sw-view: a desktop window to turn a volume in and edit its transfer function, with the
// same renderer, camera and settings as sw-render (tools/sw-view/README.md).

#include <cstdio>
#include <exception>
#include <new>

#include "core/error.h"
#include "sw-view/view_app.h"
#include "sw-view/view_options.h"

int main(int argc, char** argv) {
  try {
    const auto options = sw::tools::parseViewArguments(argc, argv);
    if (!options) return 0;
    sw::tools::ViewApp app(*options);
    return app.run();
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-view: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sw-view: out of memory (try a smaller volume or --memory-budget)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sw-view: unexpected error: %s\n", e.what());
    return 1;
  }
}
