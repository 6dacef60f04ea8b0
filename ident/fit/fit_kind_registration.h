#pragma once
// HYDROID_REGISTER_FIT_KIND(id, kind): the one registration of a fit kind, in ident/fit_kinds/ID.cc;
// configurations name it by "model": "id". `id` must be the file's name: the build generates
// builtin_fit_kinds.cc, which references the anchor of every ident/fit_kinds/*.cc so that the
// static library keeps it (a mismatch is a link error naming hydroid::fit_kind_anchors::<id>).

#include "ident/fit/fit_kind.h"

#define HYDROID_REGISTER_FIT_KIND(id, kind)                       \
  namespace hydroid::fit_kind_anchors {                           \
  extern const bool id;                                           \
  const bool id = ::hydroid::fit::register_fit_kind(#id, kind);   \
  }
