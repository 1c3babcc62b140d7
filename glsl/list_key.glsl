// The order of a pixel's fragments in the lists' sorted runs
// (list_sort.comp): by the depth interval's lower end, then by triangle ID
// (with the object bit, so that object 0 comes first where depths tie): a
// total order, the same whatever order the fragments arrived in. The key is
// (the lower end's bits made order-preserving, the ID): a float's bits as a
// uint whose order is the float's, negatives reversed below the positives,
// so that any bits, NaN included, sort.
uvec2 sort_key(uvec4 fragment)
{
    const uint bits = fragment.y;
    return uvec2(bits ^ ((bits & 0x80000000u) != 0u ? 0xFFFFFFFFu : 0x80000000u), fragment.x);
}

bool key_before(uvec2 a, uvec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
