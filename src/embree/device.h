// src/embree/device.h: the Embree room's door: an RAII device that turns Embree's errors into
// qjulia's.
#pragma once

#include <embree3/rtcore.h>
#include <qjulia/error.h>

#include <stdexcept>
#include <string>

namespace qjulia::embree {

class Device {
  public:
    // `config` is Embree's device configuration string (e.g. "threads=1"); throws EmbreeError.
    explicit Device(const char* config = nullptr);
    ~Device();
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    RTCDevice get() const { return device_; }
    // "3.13.5", from the library that is actually loaded.
    std::string version() const;
    // Throws EmbreeError if an Embree call on this device failed since the last check.
    void check(const char* operation);

  private:
    RTCDevice device_ = nullptr;
    std::string lastError_;
};

}  // namespace qjulia::embree
