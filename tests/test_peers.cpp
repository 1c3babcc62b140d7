// The benchmark's peers (apps/bench): the exact peer is the reference, FCL and
// Bullet are measured against it, and their refit and rebuild paths answer
// as a fresh peer does on the changed meshes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "peer.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "shapes.hpp"

using namespace abcd;

namespace {

using MakePeer = std::function<std::unique_ptr<bench::Peer>()>;

struct Named {
    const char* name;
    MakePeer make;
    /// What holds on this file's scenes, where both find every colliding
    /// pair: FCL's triangle test agrees with the reference; Bullet's, a
    /// penetration test made for contact points (a triangle clipped to the
    /// other's prism and under its plane), also reports triangles that do
    /// not meet (on the bunny pair: 172, from 0.0014 to 0.3 apart, each one
    /// confirmed by btPrimitiveTriangle's clip test run alone).
    bool reports_false_positives;
};

const std::vector<Named>& library_peers()
{
    static const std::vector<Named> peers{{"fcl", bench::make_fcl, false}, {"bullet", bench::make_bullet, true}};
    return peers;
}

void check_accuracy(const Named& peer, const test::Accuracy& acc)
{
    CHECK(acc.found == acc.truth);
    CHECK((acc.false_positives > 0) == peer.reports_false_positives);
}

/// What `reported` got right against `truth`, over every object pair.
test::Accuracy accuracy(const bench::FrameResult& reported, const bench::FrameResult& truth)
{
    std::map<std::pair<std::uint32_t, std::uint32_t>, const std::vector<TrianglePair>*> truths;
    test::Accuracy total;
    for (const auto& entry : truth.collisions) {
        truths[{entry.a, entry.b}] = &entry.pairs;
        total.truth += entry.pairs.size();
    }
    for (const auto& entry : reported.collisions) {
        const auto it = truths.find({entry.a, entry.b});
        const auto acc = test::accuracy(entry.pairs, it == truths.end() ? std::vector<TrianglePair>{} : *it->second);
        total.found += acc.found;
        total.false_positives += acc.false_positives;
    }
    return total;
}

std::size_t pair_count(const bench::FrameResult& result)
{
    std::size_t n = 0;
    for (const auto& entry : result.collisions) n += entry.pairs.size();
    return n;
}

void print(const char* scene, const std::string& peer, const bench::FrameResult& r, const test::Accuracy& acc)
{
    std::printf("[peers] %-28s %-44s %8.2f ms (update %7.2f, broad %5.2f, narrow %8.2f; %zu builds, %zu refits): "
                "%5zu pairs, %5zu / %5zu true = %5.1f%%, %4zu false positives\n",
                scene, peer.c_str(), r.ms, r.update_ms, r.broad_ms, r.narrow_ms, r.builds, r.refits, pair_count(r),
                acc.found, acc.truth, 100.0 * acc.hit_ratio(), acc.false_positives);
}

/// Every object of `objects` flagged as new, as a fresh peer's first frame sees it.
std::vector<bench::Object> as_new(std::vector<bench::Object> objects)
{
    for (auto& object : objects) object.deformed = object.retopologized = true;
    return objects;
}

// The quick start's second bunny: turned 40 degrees about y and moved.
Pose turned_pose()
{
    return glm::rotate(glm::translate(Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0));
}

// The folded 22 x 22 cloth (about 0.55 x 1.1) scaled up 12 times, through
// both bunnies (about 10 units): a uniform scale in the pose, which FCL and
// Bullet take into their vertices.
Pose cloth_through_bunnies()
{
    return glm::scale(
        glm::rotate(glm::translate(Pose(1.0), {-3.0, -2.0, 0.0}), glm::radians(30.0), glm::dvec3(1, 0, 0)),
        glm::dvec3(12.0));
}

}  // namespace

TEST_CASE("peers on the bunny pair: the exact peer is the reference, FCL and Bullet are measured against it", "[peers]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    // collide's --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1: turned about y, then moved.
    const Pose turned = turned_pose();
    const auto truth = test::exact_pairs(bunny, Pose(1.0), bunny, turned);
    REQUIRE(truth.size() > 300);
    const std::vector<bench::Object> first{{bunny, Pose(1.0)}, {bunny, turned}};
    std::vector<bench::Object> later = first;
    for (auto& object : later) object.deformed = object.retopologized = false;
    constexpr int kLaterFrames = 5;

    const auto exact = bench::make_exact();
    const bench::FrameResult reference = exact->frame(first);
    REQUIRE(reference.collisions.size() == 1);
    CHECK(reference.collisions[0].a == 0);
    CHECK(reference.collisions[0].b == 1);
    CHECK(reference.collisions[0].pairs == truth);
    print("bunny pair, first frame", exact->name(), reference, accuracy(reference, reference));

    for (const Named& named : library_peers()) {
        INFO(named.name);
        const auto peer = named.make();
        const bench::FrameResult r = peer->frame(first);
        const test::Accuracy acc = accuracy(r, reference);
        print("bunny pair, first frame", peer->name(), r, acc);
        check_accuracy(named, acc);
        CHECK(r.builds == 2);
        REQUIRE(r.collisions.size() == 1);
        CHECK(r.collisions[0].a == 0);
        CHECK(r.collisions[0].b == 1);
        double later_ms = 0.0;
        for (int frame = 0; frame < kLaterFrames; ++frame) {
            const bench::FrameResult again = peer->frame(later);
            CHECK(again.builds == 0);
            CHECK(again.refits == 0);
            CHECK(again.collisions == r.collisions);  // nothing moved: the same answer
            later_ms += again.ms;
        }
        std::printf("[peers] %-28s %-44s %8.2f ms per later frame (mean of %d)\n", "bunny pair, unchanged",
                    peer->name().c_str(), later_ms / kLaterFrames, kLaterFrames);
    }
    double later_ms = 0.0;
    for (int frame = 0; frame < kLaterFrames; ++frame) later_ms += exact->frame(later).ms;
    std::printf("[peers] %-28s %-44s %8.2f ms per later frame (mean of %d)\n", "bunny pair, unchanged",
                exact->name().c_str(), later_ms / kLaterFrames, kLaterFrames);
}

// Refit equals rebuild on these frames, not always: Bullet's refit keeps the
// quantization grid of its build (next test), and FCL 0.7's refit can leave
// vertices outside their OBB (peer_fcl.cpp), each losing pairs elsewhere.
TEST_CASE("peers over three objects: after deformation and tearing, refit and rebuild answer as fresh peers do",
          "[peers]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const Pose turned = turned_pose();
    const Mesh cloth = test::folded_cloth(22);
    const Pose cloth_pose = cloth_through_bunnies();

    // Frame 1 deforms the second bunny (a wave along x) and the cloth (its
    // fold pushed half as deep again, which keeps it inside the bounds of
    // Bullet's build: see the next test); frame 2 tears a strip of quads out
    // of the cloth and puts the bunny back.
    Mesh waved = bunny;
    for (auto& p : waved.positions) p.x += 0.3f * std::sin(2.0f * p.y);
    Mesh deeper = cloth;
    for (auto& p : deeper.positions) p.z *= 1.5f;
    Mesh torn{deeper.positions, {}};
    for (std::size_t t = 0; t < deeper.triangles.size(); ++t)
        if ((t / 2) % 21 != 10) torn.triangles.push_back(deeper.triangles[t]);  // quad column 10 of 21, across the fold
    REQUIRE(torn.triangles.size() < deeper.triangles.size());

    std::vector<std::vector<bench::Object>> frames{
        {{bunny, Pose(1.0)}, {bunny, turned}, {cloth, cloth_pose, true, true, true}},
        {{bunny, Pose(1.0), false, false},
         {waved, glm::translate(Pose(1.0), {0.05, 0.0, 0.0}) * turned, true, false},
         {deeper, cloth_pose, true, false, true}},
        {{bunny, Pose(1.0), false, false}, {bunny, turned, true, false}, {torn, cloth_pose, false, true, true}},
    };
    const std::size_t builds[] = {3, 0, 1}, refits[] = {0, 2, 1};

    const auto exact = bench::make_exact();
    std::vector<std::unique_ptr<bench::Peer>> peers;
    for (const auto& named : library_peers()) peers.push_back(named.make());
    std::vector<bench::FrameResult> previous(peers.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        INFO("frame " << f);
        const auto& objects = frames[f];
        // The reference, object pair by object pair.
        std::vector<bench::ObjectPairs> expected;
        for (std::uint32_t a = 0; a < objects.size(); ++a)
            for (std::uint32_t b = a; b < objects.size(); ++b) {
                if (a == b && !objects[a].self_collision) continue;
                auto pairs =
                    a == b ? test::exact_self_pairs(objects[a].mesh, objects[a].pose)
                           : test::exact_pairs(objects[a].mesh, objects[a].pose, objects[b].mesh, objects[b].pose);
                REQUIRE(!pairs.empty());  // every object pair and the cloth itself collide: all paths are exercised
                expected.push_back({a, b, std::move(pairs)});
            }
        const bench::FrameResult reference = exact->frame(objects);
        CHECK(reference.collisions == expected);
        const std::string scene = "3 objects, frame " + std::to_string(f);
        print(scene.c_str(), exact->name(), reference, accuracy(reference, reference));

        for (std::size_t k = 0; k < peers.size(); ++k) {
            INFO(library_peers()[k].name);
            const bench::FrameResult r = peers[k]->frame(objects);
            const test::Accuracy acc = accuracy(r, reference);
            print(scene.c_str(), peers[k]->name(), r, acc);
            check_accuracy(library_peers()[k], acc);
            CHECK(r.builds == builds[f]);
            CHECK(r.refits == refits[f]);
            const bench::FrameResult fresh = library_peers()[k].make()->frame(as_new(objects));
            CHECK(r.collisions == fresh.collisions);
            if (f > 0) CHECK(r.collisions != previous[k].collisions);  // the change was seen
            previous[k] = r;
        }
    }
}

TEST_CASE("Bullet's refit keeps the quantization of its build: a deformation beyond it loses pairs", "[peers]")
{
    // btGImpactQuantizedBvh quantizes boxes to 16 bits over the box of its
    // build plus one unit on each side, and refit() keeps that grid: a vertex
    // that leaves it is clamped, and so is every box over it. The cloth's
    // fold spans z in [-1.2, 1.2] once scaled (grid to +-2.2); pushed twice
    // as deep it reaches +-2.4.
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const Pose turned = turned_pose();
    const Mesh cloth = test::folded_cloth(22);
    const Pose cloth_pose = cloth_through_bunnies();
    Mesh deeper = cloth;
    for (auto& p : deeper.positions) p.z *= 2.0f;
    // The turned bunny of the other tests meets the cloth where it left the grid.
    const std::vector<bench::Object> before{{bunny, turned}, {cloth, cloth_pose}};
    const std::vector<bench::Object> after{{bunny, turned, false, false}, {deeper, cloth_pose, true, false}};
    const bench::FrameResult reference = bench::make_exact()->frame(after);
    REQUIRE(!reference.collisions.empty());
    const auto peer = bench::make_bullet();
    peer->frame(before);
    const bench::FrameResult r = peer->frame(after);
    REQUIRE(r.refits == 1);
    const bench::FrameResult f = bench::make_bullet()->frame(as_new(after));
    const test::Accuracy refitted = accuracy(r, reference), fresh = accuracy(f, reference);
    print("cloth fold x2, refitted", peer->name(), r, refitted);
    print("cloth fold x2, fresh", peer->name(), f, fresh);
    CHECK(refitted.found < fresh.found);
    CHECK(fresh.found == fresh.truth);
}

TEST_CASE("a scaled object that turns is moved, not refitted, and answers as a fresh peer does", "[peers]")
{
    // The scale of a turning pose, cbrt(det), moves in its last bits from
    // frame to frame: that must not count as a deformation.
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const Mesh cloth = test::folded_cloth(22);
    for (const Named& named : library_peers()) {
        INFO(named.name);
        const auto peer = named.make();
        for (int f = 0; f < 8; ++f) {
            const Pose pose = glm::scale(glm::rotate(glm::translate(Pose(1.0), {-3.0, -2.0, 0.0}),
                                                     glm::radians(30.0 + 7.0 * f), glm::dvec3(1, 2, 0.5)),
                                         glm::dvec3(12.0));
            const std::vector<bench::Object> objects{{bunny, Pose(1.0), f == 0, f == 0}, {cloth, pose, f == 0, f == 0}};
            const bench::FrameResult r = peer->frame(objects);
            CHECK(r.builds == (f == 0 ? 2u : 0u));
            CHECK(r.refits == 0);
            CHECK(r.collisions == named.make()->frame(as_new(objects)).collisions);
        }
    }
}

TEST_CASE("peers refuse poses their libraries cannot take and a changed object count, and stay usable", "[peers]")
{
    const Mesh box = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const Pose moved = glm::translate(Pose(1.0), {0.5, 0.5, 0.5});
    const Pose stretched = glm::scale(moved, glm::dvec3(1.0, 2.0, 1.0));
    const Pose mirrored = glm::scale(moved, glm::dvec3(-1.0));
    const std::vector<bench::Object> two{{box, Pose(1.0)}, {box, moved}};
    const bench::FrameResult reference = bench::make_exact()->frame(two);
    REQUIRE(reference.collisions.size() == 1);
    for (const Named& named : library_peers()) {
        INFO(named.name);
        const auto peer = named.make();
        const bench::FrameResult before = peer->frame(two);
        const test::Accuracy acc = accuracy(before, reference);
        CHECK(acc.found == acc.truth);
        for (const Pose& bad : {stretched, mirrored})
            CHECK_THROWS_AS(peer->frame(std::vector<bench::Object>{{box, Pose(1.0)}, {box, bad}}),
                            std::invalid_argument);
        CHECK_THROWS_AS(peer->frame(std::vector<bench::Object>{{box, Pose(1.0)}}), std::invalid_argument);
        // Nothing changed: the same answer from the structures of the first frame.
        std::vector<bench::Object> unchanged = two;
        for (auto& object : unchanged) object.deformed = object.retopologized = false;
        const bench::FrameResult after = peer->frame(unchanged);
        CHECK(after.builds == 0);
        CHECK(after.collisions == before.collisions);
    }
}
