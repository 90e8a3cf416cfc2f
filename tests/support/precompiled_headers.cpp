// The translation unit that builds the tests' shared precompiled header
// (tests/CMakeLists.txt, fv_test_headers); it holds nothing else.
