#pragma once
// Opaque-pixel links of one intermediate row (Lacroute & Levoy 1994, section 4.2): entry x
// is x while pixel x is still open (below the early-termination opacity) and points further
// right once it is finished; entry `width` is the always-open sentinel. Following the links
// skips a whole run of finished pixels at once, so their cost in later slices is one step.

namespace sw::compositor {

// The first open pixel at or after x; compresses the path it walked so that the next walk
// over the same finished run takes one step.
inline int firstOpenAtOrAfter(int* links, int x) {
  int root = x;
  while (links[root] != root) root = links[root];
  while (links[x] != root) {
    const int next = links[x];
    links[x] = root;
    x = next;
  }
  return root;
}

}  // namespace sw::compositor
