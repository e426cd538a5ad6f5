# clang-tidy configuration for the core (tools/lint/lint.sh). All enabled checks
# are errors. Switched off, with the reason:
# - readability-magic-numbers, readability-identifier-length: fixed-point
#   code is full of documented constants (65535, 32767) and SPEC's one-letter
#   names (a, w, S, T).
# - bugprone-easily-swappable-parameters: (width, height), (dim, capacity)
#   pairs are the API's vocabulary; types would not make them safer in C.
# - readability-function-cognitive-complexity: the describe and present
#   loops are kept in one function on purpose (one pass, no calls in the hot
#   loop).
# - readability-isolate-declaration: several declarations per line is the
#   core's style (see tools/lint/cppcheck-suppressions.txt).
# - cert-err33-c, bugprone-branch-clone: no stdio in the core; clones are
#   the branchless min/max forms.
# - clang-analyzer-security.insecureAPI.DeprecatedOrUnsafeBufferHandling:
#   flags every memcpy/memset; lengths are checked by the callers.
# - readability-uppercase-literal-suffix, hicpp-*: style only.
Checks: >
  -*,
  bugprone-*,
  cert-*,
  clang-analyzer-*,
  misc-*,
  portability-*,
  readability-*,
  -readability-magic-numbers,
  -readability-identifier-length,
  -bugprone-easily-swappable-parameters,
  -readability-function-cognitive-complexity,
  -readability-isolate-declaration,
  -readability-uppercase-literal-suffix,
  -cert-err33-c,
  -bugprone-branch-clone,
  -clang-analyzer-security.insecureAPI.DeprecatedOrUnsafeBufferHandling
WarningsAsErrors: '*'
HeaderFilterRegex: '.*/(include/hsart|src)/.*'
