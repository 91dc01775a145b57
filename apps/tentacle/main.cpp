// Placeholder entry point; the real CLI lands with the foundation issue.
#include <cstdio>
int main() { std::puts("tentacle " TENTACLE_VERSION); return 0; }
