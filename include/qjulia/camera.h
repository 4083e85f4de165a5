// qjulia/camera.h: pinhole and orthographic cameras, and the size of a pixel where a ray lands.
//
// The world is right-handed with y up. The camera looks down its local -z with local +y up
// (lookRotation in rotation.h); image x grows to the right and image y downward.
#pragma once

#include <qjulia/rotation.h>
#include <qjulia/scene.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <array>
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
        Ray r = rayBeforeNormalising(px, py);
        if (projection_ == Projection::Perspective) r.direction = normalize(r.direction);
        return r;
    }

    // ray(px, py) with a perspective ray's direction not yet divided by its length, for callers
    // that normalise many at once: normalize() of it gives ray()'s direction, bit for bit.
    // Orthographic rays come out whole.
    Ray rayBeforeNormalising(double px, double py) const {
        const double u = (px - 0.5 * width_) * pixelSize_;
        const double v = (0.5 * height_ - py) * pixelSize_;
        if (projection_ == Projection::Perspective)
            return {position_, forward_ + right_ * u + up_ * v};
        return {position_ + right_ * u + up_ * v, forward_};
    }

    // The width of one pixel at distance t along a ray: what a surface detail must exceed to
    // be seen. Perspective footprints grow with distance; orthographic ones do not.
    double footprint(double t) const {
        return projection_ == Projection::Perspective ? pixelSize_ * t : pixelSize_;
    }

    const Vec3<double>& forward() const { return forward_; }
    // Where the lens focuses, along the view axis: the scene's focus_distance, or look_at's.
    double focusDistance() const { return focusDistance_; }

    // OpenEXR's worldToCamera, a 4x4 matrix in rows for row vectors (p' = p M, Imath's order):
    // camera space is left-handed, with its origin at the camera, +x to the right of the
    // image, +y up and +z along the view.
    std::array<double, 16> worldToCamera() const {
        std::array<double, 16> m{};
        const Vec3<double>* axes[3] = {&right_, &up_, &forward_};
        for (int column = 0; column < 3; ++column) {
            const Vec3<double>& axis = *axes[column];
            for (int row = 0; row < 3; ++row) m[std::size_t(4 * row + column)] = axis[row];
            m[std::size_t(12 + column)] = -dot(position_, axis);
        }
        m[15] = 1;
        return m;
    }

    // OpenEXR's worldToNDC, in the same order: after the homogeneous divide (Imath's
    // multVecMatrix), x and y run from (0, 0) at the display window's top-left corner to (1, 1)
    // at its bottom-right, and pixel (px, py)'s centre is at ((px + 0.5) / width, (py + 0.5) /
    // height). Perspective: z is 1 / depth; orthographic: z is the depth.
    std::array<double, 16> worldToNdc() const {
        const double viewWidth = pixelSize_ * width_, viewHeight = pixelSize_ * height_;
        std::array<double, 16> projection{};
        projection[0] = 1 / viewWidth;
        projection[5] = -1 / viewHeight;
        if (projection_ == Projection::Perspective) {
            // (x, y, z, 1) -> (x / w + z / 2, -y / h + z / 2, 1, z)
            projection[8] = 0.5, projection[9] = 0.5, projection[11] = 1;
            projection[14] = 1;
        } else {
            // (x, y, z, 1) -> (x / w + 1 / 2, -y / h + 1 / 2, z, 1)
            projection[10] = 1;
            projection[12] = 0.5, projection[13] = 0.5, projection[15] = 1;
        }
        const std::array<double, 16> view = worldToCamera();
        std::array<double, 16> m{};
        for (std::size_t row = 0; row < 4; ++row)
            for (std::size_t column = 0; column < 4; ++column)
                for (std::size_t k = 0; k < 4; ++k)
                    m[4 * row + column] += view[4 * row + k] * projection[4 * k + column];
        return m;
    }

  private:
    Projection projection_;
    Vec3<double> position_, right_, up_, forward_;
    int width_, height_;
    double pixelSize_;
    double lensRadius_, focusDistance_ = 1;
};

}  // namespace qjulia
