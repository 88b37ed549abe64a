// cpp-httplib, as every dupin-server file includes it. httplib pulls in <resolv.h>, whose `_res`
// macro breaks Eigen (a variable name in its product kernels); httplib itself never uses it, so
// it is undefined here and the include order no longer matters.
#pragma once
#include <httplib.h>
#undef _res
