#pragma once
// The dielectric objects a ray path is inside, innermost last (Schmidt and Budge 2002,
// "Simple Nested Dielectrics in Ray Traced Images", JGT 7(2)): the innermost medium
// decides the index, so overlapping objects resolve to the one entered last, and a face of
// an object the path is inside but not innermost in is no interface at all (eta = 1).
// A fixed capacity keeps it on the stack; deeper nesting drops the outermost entry.
#include <array>

namespace snell {

struct MediumStack {
    static constexpr int kCapacity = 8;
    struct Entry {
        int object = -1;   // index into Scene::objects
        double ior = 1.0;  // its index of refraction
    };
    std::array<Entry, kCapacity> entries{};
    int size = 0;
    double outsideIor = 1.0;  // the medium around every object (Scene::outsideIor)

    // Index of the medium the ray travels in.
    double ior() const {
        return size > 0 ? entries[static_cast<std::size_t>(size - 1)].ior : outsideIor;
    }
    bool contains(int object) const;
    // The stack after crossing into `object` / out of it (unchanged if it was not inside).
    MediumStack entered(int object, double ior) const;
    MediumStack left(int object) const;
};

}  // namespace snell
