// graspd/tests/metrics/reference_qhull.cpp: a plain qhull call, kept apart from the library's
// ConvexHull6 so the tests compare against qhull used the textbook way.
#include <cstdio>
#include <limits>
#include <vector>

#include "tests/metrics/reference.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <libqhull_r/qhull_ra.h>
#pragma GCC diagnostic pop

namespace graspd::metrics::testing {

QhullReference QhullDefault(const Points6& points) {
  std::vector<double> coords(points.data(), points.data() + points.size());
  FILE* devnull = std::fopen("/dev/null", "w");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull);
  char options[] = "qhull FA";
  const int code = qh_new_qhull(qh, 6, static_cast<int>(points.cols()), coords.data(), False,
                                options, nullptr, devnull);
  QhullReference r;
  if (code == 0) {
    r.ok = true;
    r.min_offset = std::numeric_limits<double>::infinity();
    for (facetT* f = qh->facet_list; f != nullptr && f->next != nullptr; f = f->next) {
      r.min_offset = std::min(r.min_offset, -f->offset);
    }
    r.volume = qh->totvol;
  }
  int curlong = 0, totlong = 0;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(devnull);
  return r;
}

}  // namespace graspd::metrics::testing
