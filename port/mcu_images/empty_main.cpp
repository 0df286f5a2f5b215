// Entry point of eta_mcu_whole_library: the image exists to link every object of lib/ and port/
// (whole archive, no section garbage collection) under the heap wraps, so that an allocation
// anywhere in the library fails the build, whether or not an application calls that code.
int main() { return 0; }
