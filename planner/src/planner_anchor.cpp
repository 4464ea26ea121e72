// Placeholder until the module's first source lands; keeps the library target valid.
namespace primgrasp { int planner_module_anchor = 0; }
