/* beckon heap guard: an implicit linker script on every firmware and size image's link line.
 * beckon runs without a heap, so an image that links any allocator fails to link, with a
 * message naming the symbol. The map file (<image>.map, section "Archive member included
 * to satisfy reference by file (symbol)") names who pulled it in; so does
 * -Wl,--trace-symbol=<symbol>. Only the doctest runner (tests/target) links without it. */
ASSERT(!DEFINED(malloc), "beckon heap guard: malloc is linked (heap use is forbidden)")
ASSERT(!DEFINED(free), "beckon heap guard: free is linked (heap use is forbidden)")
ASSERT(!DEFINED(calloc), "beckon heap guard: calloc is linked (heap use is forbidden)")
ASSERT(!DEFINED(realloc), "beckon heap guard: realloc is linked (heap use is forbidden)")
ASSERT(!DEFINED(memalign), "beckon heap guard: memalign is linked (heap use is forbidden)")
ASSERT(!DEFINED(aligned_alloc), "beckon heap guard: aligned_alloc is linked (heap use is forbidden)")
ASSERT(!DEFINED(_malloc_r), "beckon heap guard: _malloc_r is linked (heap use is forbidden)")
ASSERT(!DEFINED(_free_r), "beckon heap guard: _free_r is linked (heap use is forbidden)")
ASSERT(!DEFINED(_calloc_r), "beckon heap guard: _calloc_r is linked (heap use is forbidden)")
ASSERT(!DEFINED(_realloc_r), "beckon heap guard: _realloc_r is linked (heap use is forbidden)")
ASSERT(!DEFINED(_memalign_r), "beckon heap guard: _memalign_r is linked (heap use is forbidden)")
ASSERT(!DEFINED(_sbrk), "beckon heap guard: _sbrk is linked (heap use is forbidden)")
ASSERT(!DEFINED(_sbrk_r), "beckon heap guard: _sbrk_r is linked (heap use is forbidden)")
/* operator new / new[] (plain, nothrow, aligned) and delete / delete[] (plain, sized,
 * aligned), Itanium C++ ABI names with a 32-bit size_t. */
ASSERT(!DEFINED(_Znwj), "beckon heap guard: operator new is linked (heap use is forbidden)")
ASSERT(!DEFINED(_Znaj), "beckon heap guard: operator new[] is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZnwjRKSt9nothrow_t), "beckon heap guard: operator new(nothrow) is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZnajRKSt9nothrow_t), "beckon heap guard: operator new[](nothrow) is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZnwjSt11align_val_t), "beckon heap guard: aligned operator new is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZnajSt11align_val_t), "beckon heap guard: aligned operator new[] is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdlPv), "beckon heap guard: operator delete is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdaPv), "beckon heap guard: operator delete[] is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdlPvj), "beckon heap guard: sized operator delete is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdaPvj), "beckon heap guard: sized operator delete[] is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdlPvSt11align_val_t), "beckon heap guard: aligned operator delete is linked (heap use is forbidden)")
ASSERT(!DEFINED(_ZdaPvSt11align_val_t), "beckon heap guard: aligned operator delete[] is linked (heap use is forbidden)")
