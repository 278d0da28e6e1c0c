#pragma once
/// @file
/// Qhull (the reentrant C library, libqhull_r) as make_convex_hull (convex_hull.hpp) calls it:
/// its declarations, its exit codes, a stream for its messages and a run whose state is freed
/// on every path. Apart from the hull's construction so that everything that has to know
/// Qhull's names and macros, and the list of macros to undo, is in one place, and the
/// construction reads as plain C++.
///
/// Qhull's headers are included inside namespace rigid::detail::qhull_c and every macro they
/// define is `#undef`'d at the end of this file, so a translation unit that includes rigid sees
/// none of Qhull's names (True, False, boolT, realT, qh, FORALLfacets, facetT, ...). Only its
/// include guards (qhDEFlibqhull, qhDEFuser, qhDEFmem, qhDEFset, qhDEFstat, DEFsetT, DEFqhT,
/// DEFqhstatT, DEFcountT) stay defined, so that Qhull cannot be declared twice. To use Qhull
/// directly as well, include `<libqhull_r/libqhull_r.h>` before any rigid header: this file then
/// uses those global declarations and leaves the macros alone (included after rigid, the
/// guards make it declare nothing).
/// Qhull writes diagnostics to a FILE*: it gets an in-memory stream, whose text goes into the
/// exception, so nothing reaches stderr.

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

// The C headers Qhull's headers include, at global scope first: their guards then keep them
// out of the namespace Qhull is included into.
#include <float.h>
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rigid/error.hpp"

// Qhull's declarations are the implementation's, not API: Doxygen skips this block (it would
// otherwise look for Qhull's header, included inside a namespace, and warn that it is missing).
/// @cond
#if defined(qhDEFlibqhull)
#define RIGID_QHULL_INCLUDED_FIRST 1
namespace rigid::detail::qhull_c {
using ::facetT;
using ::qh_freeqhull;
using ::qh_memfreeshort;
using ::qh_new_qhull;
using ::qh_zero;
using ::qhT;
using ::ridgeT;
using ::setelemT;
using ::setT;
using ::vertexT;
}  // namespace rigid::detail::qhull_c
#else
namespace rigid::detail::qhull_c {
#include <libqhull_r/libqhull_r.h>
}  // namespace rigid::detail::qhull_c
#endif
/// @endcond

namespace rigid::detail::hull {

// Qhull's exit codes (libqhull_r.h), kept as constants because its macros are removed below.
inline constexpr int qhull_ok = 0;
inline constexpr int qhull_error_singular = 2;  // flat input: no initial simplex
inline constexpr int qhull_error_memory = 4;

// A FILE* that collects text in memory (POSIX open_memstream), or a temporary file where
// that is missing; read back once, closed on every path.
class CapturedStream {
 public:
  CapturedStream() {
#if defined(__unix__) || defined(__APPLE__)
    file_ = ::open_memstream(&buffer_, &size_);
#endif
    if (!file_) file_ = std::tmpfile();
    if (!file_) throw Error("convex hull: could not open a stream for Qhull's messages");
  }
  CapturedStream(const CapturedStream&) = delete;
  CapturedStream& operator=(const CapturedStream&) = delete;
  ~CapturedStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  [[nodiscard]] std::FILE* get() const { return file_; }

  // Everything written so far, trimmed and cut to a length that suits an exception message.
  [[nodiscard]] std::string text() {
    std::string s;
    std::fflush(file_);
    if (buffer_) {
      s.assign(buffer_, size_);
    } else {
      const long end = std::ftell(file_);
      if (end > 0 && std::fseek(file_, 0, SEEK_SET) == 0) {
        s.resize(static_cast<std::size_t>(end));
        s.resize(std::fread(s.data(), 1, s.size(), file_));
      }
    }
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    constexpr std::size_t max_length = 2000;
    if (s.size() > max_length) s = s.substr(0, max_length) + " ...";
    return s.empty() ? std::string("(no message)") : s;
  }

 private:
  std::FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
};

// One Qhull computation: its state is freed on every path out (Qhull allocates from its own
// pools; qh_freeqhull and qh_memfreeshort hand everything back).
class QhullRun {
 public:
  explicit QhullRun(std::FILE* err) : qh_(std::make_unique<qhull_c::qhT>()) { qhull_c::qh_zero(qh_.get(), err); }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  ~QhullRun() {
    qhull_c::qh_freeqhull(qh_.get(), 0u);  // 0: free the long memory; the short pools next
    int still_long = 0, total_long = 0;
    qhull_c::qh_memfreeshort(qh_.get(), &still_long, &total_long);
  }
  [[nodiscard]] qhull_c::qhT* get() const { return qh_.get(); }

 private:
  std::unique_ptr<qhull_c::qhT> qh_;
};

// The elements of a Qhull set (a NULL-terminated array of pointers; an empty set may be NULL).
template <typename E, typename F>
void for_each_in(qhull_c::setT* set, F&& f) {
  if (!set) return;
  for (qhull_c::setelemT* e = set->e; e->p; ++e) f(static_cast<E*>(e->p));
}

}  // namespace rigid::detail::hull

// Every macro libqhull_r.h defines (listed with g++ -dM), except its include guards
// (qhDEF*, DEF*T), which stay so that a later #include of it cannot declare Qhull twice.
#if !defined(RIGID_QHULL_INCLUDED_FIRST)
#undef COUNTmax
#undef FORALLfacets
#undef FORALLpoint_
#undef FORALLpoints
#undef FORALLvertices
#undef FOREACHelem_
#undef FOREACHfacet_
#undef FOREACHfacet_i_
#undef FOREACHneighbor_
#undef FOREACHneighbor_i_
#undef FOREACHpoint_
#undef FOREACHpoint_i_
#undef FOREACHridge_
#undef FOREACHridge_i_
#undef FOREACHset_
#undef FOREACHsetelement_
#undef FOREACHsetelement_i_
#undef FOREACHsetelementreverse12_
#undef FOREACHsetelementreverse_
#undef FOREACHvertex_
#undef FOREACHvertex_i_
#undef False
#undef MAYdebugx
#undef MSG_ERROR
#undef MSG_FIX
#undef MSG_MAXLEN
#undef MSG_OUTPUT
#undef MSG_QHULL_ERROR
#undef MSG_STDERR
#undef MSG_TRACE0
#undef MSG_TRACE1
#undef MSG_TRACE2
#undef MSG_TRACE3
#undef MSG_TRACE4
#undef MSG_TRACE5
#undef MSG_WARNING
#undef QHULL_LIB_CHECK
#undef QHULL_LIB_CHECK_RBOX
#undef QHULL_LIB_TYPE
#undef QHULL_NON_REENTRANT
#undef QHULL_QH_POINTER
#undef QHULL_REENTRANT
#undef REALepsilon
#undef REALfloat
#undef REALmax
#undef REALmin
#undef SETaddr_
#undef SETelem_
#undef SETelemaddr_
#undef SETelemsize
#undef SETelemt_
#undef SETempty_
#undef SETfirst_
#undef SETfirstt_
#undef SETindex_
#undef SETref_
#undef SETreturnsize_
#undef SETsecond_
#undef SETsecondt_
#undef SETsizeaddr_
#undef SETtruncate_
#undef True
#undef boolT
#undef coordT
#undef flagT
#undef getid_
#undef otherfacet_
#undef pointT
#undef qh_ALL
#undef qh_BESTcentrum
#undef qh_BESTcentrum2
#undef qh_BESTnonconvex
#undef qh_CLOCKtype
#undef qh_COMPUTEfurthest
#undef qh_COPLANARratio
#undef qh_CPUclock
#undef qh_DEFAULTbox
#undef qh_DEFAULTzbox
#undef qh_DIMmergeVertex
#undef qh_DIMreduceBuild
#undef qh_DISToutside
#undef qh_ERRdebug
#undef qh_ERRinput
#undef qh_ERRmem
#undef qh_ERRnone
#undef qh_ERRother
#undef qh_ERRprec
#undef qh_ERRqhull
#undef qh_ERRsingular
#undef qh_ERRtopology
#undef qh_ERRwide
#undef qh_FILENAMElen
#undef qh_FILEstderr
#undef qh_False
#undef qh_HASHfactor
#undef qh_INFINITE
#undef qh_INITIALmax
#undef qh_INITIALsearch
#undef qh_IScheckmax
#undef qh_ISnewfacets
#undef qh_JOGGLEagain
#undef qh_JOGGLEdefault
#undef qh_JOGGLEincrease
#undef qh_JOGGLEmaxincrease
#undef qh_JOGGLEmaxretry
#undef qh_JOGGLEretry
#undef qh_KEEPstatistics
#undef qh_MAXcheckpoint
#undef qh_MAXcoplanarcentrum
#undef qh_MAXnarrow
#undef qh_MAXnewcentrum
#undef qh_MAXnewmerges
#undef qh_MAXnummerge
#undef qh_MAXoutside
#undef qh_MEMalign
#undef qh_MEMbufsize
#undef qh_MEMinitbuf
#undef qh_NOupper
#undef qh_OPTIONline
#undef qh_ORIENTclock
#undef qh_POINTSmax
#undef qh_QUICKhelp
#undef qh_RANDOMint
#undef qh_RANDOMmax
#undef qh_RANDOMseed_
#undef qh_RANDOMtype
#undef qh_RATIOconcavehorizon
#undef qh_RATIOconvexmerge
#undef qh_RATIOcoplanarapex
#undef qh_RATIOcoplanaroutside
#undef qh_RATIOmaxsimplex
#undef qh_RATIOnearinside
#undef qh_RATIOpinchedsubridge
#undef qh_RATIOtrypinched
#undef qh_RATIOtwisted
#undef qh_REAL_1
#undef qh_REAL_2n
#undef qh_REAL_3n
#undef qh_REALdigits
#undef qh_RESETvisible
#undef qh_SEARCHdist
#undef qh_SECticks
#undef qh_TRACEshort
#undef qh_True
#undef qh_USEfindbestnew
#undef qh_VERIFYdirect
#undef qh_WARNnarrow
#undef qh_WIDEcoplanar
#undef qh_WIDEduplicate
#undef qh_WIDEdupridge
#undef qh_WIDEmaxoutside
#undef qh_WIDEmaxoutside2
#undef qh_WIDEpinched
#undef qh_ZEROdelaunay
#undef qh_memalloc_
#undef qh_memfree_
#undef qhmem_ERRmem
#undef qhmem_ERRqhull
#undef realT
#undef wadd_
#undef wmax_
#undef wmin_
#undef wval_
#undef wwadd_
#undef wwmax_
#undef wwval_
#undef zadd_
#undef zdef_
#undef zinc_
#undef zmax_
#undef zmin_
#undef zval_
#undef zzadd_
#undef zzdef_
#undef zzinc_
#undef zzval_
#endif
#undef RIGID_QHULL_INCLUDED_FIRST
