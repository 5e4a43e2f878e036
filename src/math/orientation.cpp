#include "math/orientation.hpp"

namespace attitude {

namespace {
template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;
}  // namespace

std::string_view representation_name(Representation r) {
    switch (r) {
        case Representation::Fixed:
            return "fixed";
        case Representation::Euler:
            return "euler";
        case Representation::AxisAngle:
            return "axis";
        case Representation::Quaternion:
            return "quat";
        case Representation::ExpMap:
            return "exp";
        case Representation::Matrix:
            return "matrix";
        case Representation::Look:
            return "look";
    }
    return "?";
}

Orientation::Orientation(Form form) : form_(std::move(form)) {
    std::visit(Overloaded{
                   [&](const Quat& q) {
                       quat_ = normalized(q);
                       matrix_ = to_matrix(quat_);
                   },
                   [&](const Mat3& m) {
                       matrix_ = m;
                       quat_ = quat_from_matrix(m);
                   },
                   [&](const DirectionCosines& d) {
                       matrix_ = d.matrix;
                       quat_ = quat_from_matrix(d.matrix);
                   },
                   [&](const auto& f) {
                       matrix_ = to_matrix(f);
                       quat_ = quat_from_matrix(matrix_);
                   },
               },
               form_);
}

Representation Orientation::representation() const {
    return static_cast<Representation>(form_.index());
}

FixedAngles Orientation::fixed(AxisOrder order) const {
    if (const auto* f = std::get_if<FixedAngles>(&form_); f && f->order == order) return *f;
    if (const auto* e = std::get_if<EulerAngles>(&form_); e && e->order.reversed() == order)
        return to_fixed(*e);  // the same numbers, Eq 2.23
    return fixed_from_matrix(matrix_, order);
}

EulerAngles Orientation::euler(AxisOrder order) const {
    if (const auto* e = std::get_if<EulerAngles>(&form_); e && e->order == order) return *e;
    if (const auto* f = std::get_if<FixedAngles>(&form_); f && f->order.reversed() == order)
        return to_euler(*f);
    return euler_from_matrix(matrix_, order);
}

AxisAngle Orientation::axis_angle() const {
    if (const auto* aa = std::get_if<AxisAngle>(&form_)) return {normalized(aa->axis), aa->angle};
    return axis_angle_from_quat(quat_);
}

ExpMap Orientation::exp_map() const {
    if (const auto* e = std::get_if<ExpMap>(&form_)) return reduced(*e);
    return exp_from_quat(quat_);
}

}  // namespace attitude
