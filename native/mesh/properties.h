// Named, typed per-element arrays, after pmp-library's properties.h: SurfaceMesh keeps one
// PropertyContainer per element kind, grows its arrays with the elements and compacts them in
// garbage_collection(), so that an algorithm's per-element data never needs re-indexing by hand.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace lwr {

enum class Element { Vertex, Halfedge, Edge, Face };

class PropertyArrayBase {
public:
    explicit PropertyArrayBase(std::string name) : name_(std::move(name)) {}
    virtual ~PropertyArrayBase() = default;
    const std::string& name() const { return name_; }

    virtual void push_back() = 0;
    virtual void reserve(size_t n) = 0;
    //! Moves entry i to map[i] where map[i] >= 0 (map increases on those) and keeps n entries.
    virtual void compact(const std::vector<int>& map, size_t n) = 0;
    virtual void shrink_to_fit() = 0;
    virtual std::unique_ptr<PropertyArrayBase> clone() const = 0;
    //! Takes the values of `other` if it holds the same type (copied, or moved from `other`).
    virtual bool assign(const PropertyArrayBase& other) = 0;
    virtual bool take(PropertyArrayBase& other) = 0;

private:
    std::string name_;
};

template <class T>
class PropertyArray final : public PropertyArrayBase {
    static_assert(!std::is_same_v<T, bool>, "use uint8_t: std::vector<bool> packs bits, so parallel writes race");

public:
    PropertyArray(std::string name, T value, size_t n)
        : PropertyArrayBase(std::move(name)), data_(n, value), default_(std::move(value)) {}

    void push_back() override { data_.push_back(default_); }
    void reserve(size_t n) override { data_.reserve(n); }
    void compact(const std::vector<int>& map, size_t n) override {
        for (size_t i = 0; i < map.size(); ++i)
            if (map[i] >= 0 && static_cast<size_t>(map[i]) != i) data_[map[i]] = std::move(data_[i]);
        data_.resize(n, default_);
    }
    void shrink_to_fit() override { data_.shrink_to_fit(); }
    std::unique_ptr<PropertyArrayBase> clone() const override { return std::make_unique<PropertyArray>(*this); }
    bool assign(const PropertyArrayBase& other) override {
        const auto* o = dynamic_cast<const PropertyArray*>(&other);
        if (o) data_ = std::vector<T>(o->data_), default_ = o->default_;  // a fresh copy: no spare capacity
        return o != nullptr;
    }
    bool take(PropertyArrayBase& other) override {
        auto* o = dynamic_cast<PropertyArray*>(&other);
        if (o) data_ = std::move(o->data_), default_ = o->default_;
        return o != nullptr;
    }

    std::vector<T> data_;
    T default_;
};

//! A handle to one property of one mesh object: an index into it is a plain array index. It stays
//! valid while that object has the property, through growth, garbage_collection() and assignments
//! of meshes that have a property of the same name and type; a copy of the mesh has its own
//! arrays (get them from the copy by name).
template <class T, Element E>
class Property {
public:
    using value_type = T;
    static constexpr Element kind = E;

    Property() = default;
    explicit Property(PropertyArray<T>* array) : array_(array) {}
    explicit operator bool() const { return array_ != nullptr; }

    T& operator[](int i) { return array_->data_[i]; }
    const T& operator[](int i) const { return array_->data_[i]; }
    //! All values, one per element including deleted ones; keep its size.
    std::vector<T>& vector() { return array_->data_; }
    const std::vector<T>& vector() const { return array_->data_; }
    const std::string& name() const { return array_->name(); }

private:
    template <class, Element>
    friend class Property;
    friend class PropertyContainer;
    PropertyArray<T>* array_ = nullptr;
};

template <class T>
using VertexProperty = Property<T, Element::Vertex>;
template <class T>
using HalfedgeProperty = Property<T, Element::Halfedge>;
template <class T>
using EdgeProperty = Property<T, Element::Edge>;
template <class T>
using FaceProperty = Property<T, Element::Face>;

//! The properties of one element kind, all of size() entries.
class PropertyContainer {
public:
    PropertyContainer() = default;
    PropertyContainer(const PropertyContainer& other) : size_(other.size_) {
        for (const auto& a : other.arrays_) arrays_.push_back(a->clone());
    }
    PropertyContainer(PropertyContainer&& other) noexcept = default;
    // Assignment keeps this container's arrays that `other` has too (same name and type), so
    // that their handles stay valid; the others are dropped.
    PropertyContainer& operator=(const PropertyContainer& other) {
        if (this != &other) rebuild_from<false>(other);
        return *this;
    }
    PropertyContainer& operator=(PropertyContainer&& other) {
        if (this != &other) rebuild_from<true>(other);
        return *this;
    }

    size_t size() const { return size_; }
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& a : arrays_) out.push_back(a->name());
        return out;
    }

    //! \throw std::logic_error if a property of that name exists.
    template <class P>
    P add(const std::string& name, typename P::value_type value) {
        if (find(name)) throw std::logic_error("property \"" + name + "\" exists already");
        auto array = std::make_unique<PropertyArray<typename P::value_type>>(name, std::move(value), size_);
        P p(array.get());
        arrays_.push_back(std::move(array));
        return p;
    }
    //! An invalid handle if there is no property of that name and type.
    template <class P>
    P get(const std::string& name) const {
        return P(dynamic_cast<PropertyArray<typename P::value_type>*>(find(name)));
    }
    template <class P>
    void remove(P& p) {
        for (auto it = arrays_.begin(); it != arrays_.end(); ++it)
            if (it->get() == p.array_) {
                arrays_.erase(it);
                break;
            }
        p = P();
    }

    void push_back() {
        for (auto& a : arrays_) a->push_back();
        ++size_;
    }
    void reserve(size_t n) {
        for (auto& a : arrays_) a->reserve(n);
    }
    void compact(const std::vector<int>& map, size_t n) {
        for (auto& a : arrays_) a->compact(map, n);
        size_ = n;
    }
    void shrink_to_fit() {
        for (auto& a : arrays_) a->shrink_to_fit();
    }

private:
    PropertyArrayBase* find(const std::string& name) const {
        for (const auto& a : arrays_)
            if (a && a->name() == name) return a.get();
        return nullptr;
    }
    template <bool kMove, class Other>
    void rebuild_from(Other& other) {
        std::vector<std::unique_ptr<PropertyArrayBase>> arrays;
        for (auto& theirs : other.arrays_) {
            auto mine = arrays_.begin();
            while (mine != arrays_.end() && !(*mine && (*mine)->name() == theirs->name())) ++mine;
            bool reused = false;
            if (mine != arrays_.end()) {
                if constexpr (kMove)
                    reused = (*mine)->take(*theirs);
                else
                    reused = (*mine)->assign(*theirs);
            }
            if (reused)
                arrays.push_back(std::move(*mine));
            else if constexpr (kMove)
                arrays.push_back(std::move(theirs));
            else
                arrays.push_back(theirs->clone());
        }
        arrays_ = std::move(arrays);
        size_ = other.size_;
    }

    std::vector<std::unique_ptr<PropertyArrayBase>> arrays_;
    size_t size_ = 0;
};

}  // namespace lwr
