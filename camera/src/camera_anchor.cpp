// Placeholder until the module's first source lands; keeps the library target valid.
namespace primgrasp { int camera_module_anchor = 0; }
