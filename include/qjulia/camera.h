// qjulia/camera.h: pinhole and orthographic cameras, and the size of a pixel where a ray lands.
//
// The world is right-handed with y up. The camera looks down its local -z with local +y up
// (lookRotation in rotation.h); image x grows to the right and image y downward.
#pragma once

#include <qjulia/rotation.h>
#include <qjulia/scene.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace qjulia {

struct Ray {
    Vec3<double> origin;
    Vec3<double> direction;  // unit length
};

class Camera {
  public:
    Camera(const CameraDesc& desc, int imageWidth, int imageHeight)
        : projection_(desc.projection),
          position_(desc.position),
          width_(imageWidth),
          height_(imageHeight),
          lensRadius_(0.5 * desc.aperture) {
        const Quaternion<double> orientation =
            desc.orientation ? *desc.orientation
                             : lookRotation(desc.lookAt - desc.position, desc.up);
        right_ = rotate(orientation, Vec3<double>{1, 0, 0});
        up_ = rotate(orientation, Vec3<double>{0, 1, 0});
        forward_ = rotate(orientation, Vec3<double>{0, 0, -1});
        const double viewHeight = projection_ == Projection::Perspective
                                      ? 2 * std::tan(desc.fov * std::numbers::pi / 360)
                                      : desc.height;
        pixelSize_ = viewHeight / imageHeight;  // radians (perspective) or world units
        focusDistance_ = desc.focusDistance > 0
                             ? desc.focusDistance
                             : std::max(dot(desc.lookAt - desc.position, forward_), 1e-6);
    }

    bool hasLens() const { return lensRadius_ > 0; }

    // The thin-lens ray through image position (px, py) and lens point (lensX, lensY) of the
    // unit disc: every ray through the same pixel meets at the focus plane, so objects there
    // stay sharp and the rest blur with distance from it.
    Ray ray(double px, double py, double lensX, double lensY) const {
        const Ray pinhole = ray(px, py);
        if (lensRadius_ <= 0) return pinhole;
        const Vec3<double> offset = (right_ * lensX + up_ * lensY) * lensRadius_;
        if (projection_ == Projection::Orthographic) {
            const Vec3<double> focus = pinhole.origin + pinhole.direction * focusDistance_;
            return {pinhole.origin + offset, normalize(focus - (pinhole.origin + offset))};
        }
        const Vec3<double> focus =
            pinhole.origin +
            pinhole.direction * (focusDistance_ / dot(pinhole.direction, forward_));
        return {pinhole.origin + offset, normalize(focus - pinhole.origin - offset)};
    }

    // The ray through image position (px, py), in pixels from the top-left corner.
    Ray ray(double px, double py) const {
        const double u = (px - 0.5 * width_) * pixelSize_;
        const double v = (0.5 * height_ - py) * pixelSize_;
        if (projection_ == Projection::Perspective)
            return {position_, normalize(forward_ + right_ * u + up_ * v)};
        return {position_ + right_ * u + up_ * v, forward_};
    }

    // The width of one pixel at distance t along a ray: what a surface detail must exceed to
    // be seen. Perspective footprints grow with distance; orthographic ones do not.
    double footprint(double t) const {
        return projection_ == Projection::Perspective ? pixelSize_ * t : pixelSize_;
    }

    const Vec3<double>& forward() const { return forward_; }

  private:
    Projection projection_;
    Vec3<double> position_, right_, up_, forward_;
    int width_, height_;
    double pixelSize_;
    double lensRadius_, focusDistance_ = 1;
};

}  // namespace qjulia
