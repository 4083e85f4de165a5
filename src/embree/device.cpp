// src/embree/device.cpp
#include "src/embree/device.h"

#include <fmt/format.h>

namespace qjulia::embree {

namespace {

const char* errorName(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE:
            return "none";
        case RTC_ERROR_UNKNOWN:
            return "unknown";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
    }
    return "unrecognised";
}

// Embree reports an error through this callback and a sticky per-device code. The callback
// keeps the message, which carries more than the code, for Device::check to throw.
void recordErrorCallback(void* userPtr, RTCError code, const char* message) {
    auto* lastError = static_cast<std::string*>(userPtr);
    *lastError = fmt::format("{} ({})", message ? message : "", errorName(code));
}

}  // namespace

Device::Device(const char* config) {
    device_ = rtcNewDevice(config);
    if (!device_) {
        const RTCError code = rtcGetDeviceError(nullptr);
        throw EmbreeError(fmt::format("cannot create the Embree device: {}", errorName(code)));
    }
    rtcSetDeviceErrorFunction(device_, recordErrorCallback, &lastError_);
}

void Device::check(const char* operation) {
    const RTCError code = rtcGetDeviceError(device_);
    if (code == RTC_ERROR_NONE) return;
    std::string message = lastError_.empty() ? errorName(code) : lastError_;
    lastError_.clear();
    throw EmbreeError(fmt::format("Embree: {} failed: {}", operation, message));
}

Device::~Device() {
    if (device_) rtcReleaseDevice(device_);
}

std::string Device::version() const {
    const auto major = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION_MAJOR);
    const auto minor = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION_MINOR);
    const auto patch = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION_PATCH);
    return fmt::format("{}.{}.{}", major, minor, patch);
}

}  // namespace qjulia::embree
