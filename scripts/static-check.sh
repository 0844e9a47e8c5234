#!/usr/bin/env bash
# Static analysis of the C++ sources with cppcheck (Debian's cppcheck 2.10), at the level the
# project holds itself to: every warning, performance and portability check, zero findings.
# Suppressions, each with its reason, are inline (`// cppcheck-suppress id`) beside the code.
# ctest runs it as `static_check` (label lint). Usage: scripts/static-check.sh
set -euo pipefail
cd "$(dirname "$0")/.."
exec cppcheck --enable=warning,performance,portability --inline-suppr --std=c++20 \
  --error-exitcode=1 --quiet -I. core config io stats studies app
