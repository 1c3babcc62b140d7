// abcd: which declarations a shared libabcd exports.
#pragma once

// The library is compiled with hidden visibility (and linked with a version
// script that keeps only abcd:: names), so a shared build exports the public
// API and nothing of its internals or of the libraries it uses. The same
// attribute is harmless in a static build.
#if defined(__GNUC__) || defined(__clang__)
#define ABCD_API __attribute__((visibility("default")))
#else
#define ABCD_API
#endif
