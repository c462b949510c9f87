#include "contacts.h"

#include "support/convex_solid.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <algorithm>
#include <cstdint>
#include <memory>

namespace pileplan::grounding {

namespace {

// Box-box contacts come as the clipped contact polygon (up to 8 points); keep all of them.
constexpr std::size_t kMaxContacts = 16;
// The prism that stands in for a cylinder in the separating-axis test.
constexpr int kPrismSides = 32;

std::shared_ptr<fcl::CollisionGeometryd> inflated_geometry(const Object& o, double margin) {
  switch (o.shape) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(o.extents + Eigen::Vector3d::Constant(2 * margin));
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.radius + margin, o.height + 2 * margin);
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(o.radius + margin);
  }
  return nullptr;
}

struct Collected {
  std::vector<ObjectContacts>* out;
};

// Index stored in the object's user data; fcl hands objects back as pointers.
int index_of(const fcl::CollisionObjectd* o) {
  return static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData()));
}

void narrow_phase(const fcl::CollisionObjectd* o1, const fcl::CollisionObjectd* o2,
                  std::vector<ObjectContacts>& out) {
  fcl::CollisionRequestd request(kMaxContacts, true);
  fcl::CollisionResultd result;
  if (fcl::collide(o1, o2, request, result) == 0) return;
  int a = index_of(o1), b = index_of(o2);
  const bool swapped = a > b;
  if (swapped) std::swap(a, b);
  ObjectContacts c;
  c.a = a;
  c.b = b;
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    const auto& k = result.getContact(i);
    // fcl's normal points from o1 to o2; make it point from a to b.
    Eigen::Vector3d n = k.normal;
    if (swapped) n = -n;
    if (n.squaredNorm() > 0) n.normalize();
    c.points.push_back(k.pos);
    c.normals.push_back(n);
  }
  if (!c.points.empty()) out.push_back(std::move(c));
}

bool broad_phase_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  narrow_phase(o1, o2, *static_cast<Collected*>(data)->out);
  return false;  // false: keep going
}

std::unique_ptr<fcl::CollisionObjectd> collision_object(const Object& o, double margin) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = o.orientation.toRotationMatrix();
  tf.translation() = o.position;
  auto obj = std::make_unique<fcl::CollisionObjectd>(inflated_geometry(o, margin), tf);
  obj->computeAABB();
  return obj;
}

}  // namespace

struct IntersectionTest::Impl {
  double margin = 0;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> others;
};

IntersectionTest::IntersectionTest(const std::vector<Object>& others, double margin)
    : impl_(std::make_unique<Impl>()) {
  impl_->margin = margin;
  for (const Object& o : others) impl_->others.push_back(collision_object(o, margin));
}

IntersectionTest::~IntersectionTest() = default;

std::vector<int> IntersectionTest::hits(const Object& moving, bool first_only) const {
  const auto m = collision_object(moving, impl_->margin);
  std::vector<int> out;
  const fcl::CollisionRequestd request(1, false);
  for (std::size_t i = 0; i < impl_->others.size(); ++i) {
    const fcl::CollisionObjectd& o = *impl_->others[i];
    if (!m->getAABB().overlap(o.getAABB())) continue;
    fcl::CollisionResultd result;
    if (fcl::collide(m.get(), &o, request, result) == 0) continue;
    out.push_back(static_cast<int>(i));
    if (first_only) break;
  }
  return out;
}

std::vector<ObjectContacts> find_contacts(const Scene& scene, double margin, bool broad_phase) {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  objects.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    auto obj = collision_object(scene.objects[i], margin);
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    objects.push_back(std::move(obj));
  }
  std::vector<ObjectContacts> out;
  if (broad_phase) {
    fcl::DynamicAABBTreeCollisionManagerd manager;
    std::vector<fcl::CollisionObjectd*> raw;
    raw.reserve(objects.size());
    for (auto& o : objects) raw.push_back(o.get());
    manager.registerObjects(raw);
    manager.setup();
    Collected data{&out};
    manager.collide(&data, broad_phase_callback);
  } else {
    for (std::size_t i = 0; i < objects.size(); ++i)
      for (std::size_t j = i + 1; j < objects.size(); ++j)
        narrow_phase(objects[i].get(), objects[j].get(), out);
  }
  std::sort(out.begin(), out.end(), [](const ObjectContacts& x, const ObjectContacts& y) {
    return std::pair(x.a, x.b) < std::pair(y.a, y.b);
  });
  // FCL's GJK/EPA normal between a cylinder and a box or another cylinder can point sideways
  // (a lying cylinder in the middle of a table got a horizontal normal); the separating-axis
  // test on the cylinder's prism gives the normal of the faces that really meet.
  for (ObjectContacts& c : out) {
    const Object& oa = scene.objects[static_cast<std::size_t>(c.a)];
    const Object& ob = scene.objects[static_cast<std::size_t>(c.b)];
    if (oa.shape == ShapeType::kSphere || ob.shape == ShapeType::kSphere) continue;
    if (oa.shape != ShapeType::kCylinder && ob.shape != ShapeType::kCylinder) continue;
    const Eigen::Vector3d n =
        separating_axis(convex_solid(oa, 0, kPrismSides), convex_solid(ob, 0, kPrismSides), 1e-3);
    for (auto& k : c.normals) k = n;
  }
  return out;
}

}  // namespace pileplan::grounding
