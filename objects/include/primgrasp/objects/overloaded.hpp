#pragma once
/// A visitor made of lambdas for std::visit over the primitive (and shape-model) variants:
/// std::visit(Overloaded{[](const Sphere&) {...}, [](const Cylinder&) {...}}, primitive).

namespace primgrasp {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace primgrasp
