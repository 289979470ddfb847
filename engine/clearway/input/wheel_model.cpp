#include "clearway/input/wheel_model.hpp"

#include "clearway/input/logitech_classic.hpp"
#include "clearway/input/thrustmaster_t300rs.hpp"

namespace cw::input {

std::optional<WheelIdentity> identify_wheel(std::uint16_t vendor_id, std::uint16_t product_id,
                                            std::uint16_t release_number) {
  if (vendor_id == kVendorLogitech) {
    switch (product_id) {
      case kProductG29:
        return WheelIdentity{WheelModel::logitech_g29, false};
      case kProductG27:
        return WheelIdentity{WheelModel::logitech_g27, false};
      case kProductG25:
        return WheelIdentity{WheelModel::logitech_g25, false};
      case kProductDfgt:
        return WheelIdentity{WheelModel::logitech_dfgt, false};
      case kProductDrivingForceEx:
        // bcdDevice masks and values of hid-lg4ff's lg4ff_ident_info, most specific first.
        if ((release_number & 0xfff8) == 0x1350) return WheelIdentity{WheelModel::logitech_g29, true};
        if ((release_number & 0xfff0) == 0x1230) return WheelIdentity{WheelModel::logitech_g27, true};
        if ((release_number & 0xff00) == 0x1300) return WheelIdentity{WheelModel::logitech_dfgt, true};
        if ((release_number & 0xff00) == 0x1200) return WheelIdentity{WheelModel::logitech_g25, true};
        return std::nullopt;  // a genuine DF-EX: no native mode, not supported
      default:
        return std::nullopt;
    }
  }
  if (vendor_id == kVendorThrustmaster &&
      (product_id == kProductT300rsPs3 || product_id == kProductT300rsPs3Adv))
    return WheelIdentity{WheelModel::thrustmaster_t300rs, false};
  return std::nullopt;
}

const char* wheel_name(WheelModel model) {
  switch (model) {
    case WheelModel::logitech_g29:
      return "Logitech G29";
    case WheelModel::logitech_g27:
      return "Logitech G27";
    case WheelModel::logitech_g25:
      return "Logitech G25";
    case WheelModel::logitech_dfgt:
      return "Logitech Driving Force GT";
    case WheelModel::thrustmaster_t300rs:
      return "Thrustmaster T300RS";
  }
  return "steering wheel";
}

float wheel_peak_torque_nm(WheelModel model) {
  switch (model) {
    case WheelModel::logitech_g29:
      return 2.2f;
    case WheelModel::logitech_g27:
      return 2.2f;
    case WheelModel::logitech_g25:
      return 2.0f;
    case WheelModel::logitech_dfgt:
      return 2.0f;
    case WheelModel::thrustmaster_t300rs:
      return 3.9f;
  }
  return 2.0f;
}

bool parse_wheel_report(WheelModel model, std::span<const std::uint8_t> report, WheelState& out) {
  if (model == WheelModel::thrustmaster_t300rs) return parse_t300rs_report(report, out);
  return parse_logitech_report(model, report, out);
}

WheelButtonMap wheel_button_map(WheelModel model) {
  switch (model) {
    // G29 (Linux order): 0 cross, 1 square, 2 circle, 3 triangle, 4 right paddle, 5 left paddle, 6 R2, 7 L2,
    // 8 share, 9 options, 10 R3, 11 L3, 12..17 shifter 1..6, 18 reverse, 19 +, 20 -, 21/22 dial, 23 enter.
    case WheelModel::logitech_g29:
      return {4, 5, 2, 9, 3, 1, 12};
    case WheelModel::logitech_g27:
      return {4, 5, 1, 3, 2, 0, 8};
    case WheelModel::logitech_g25:
      return {4, 5, 1, 3, 2, 0, 8};
    case WheelModel::logitech_dfgt:
      return {4, 5, 1, 3, 2, 0, -1};
    case WheelModel::thrustmaster_t300rs:
      return {0, 1, 2, 3, 4, 5, -1};
  }
  return {-1, -1, -1, -1, -1, -1, -1};
}

}  // namespace cw::input
