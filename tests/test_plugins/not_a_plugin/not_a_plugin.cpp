// An ordinary shared library, not a Kestrel plugin.
extern "C" int some_function() { return 42; }
