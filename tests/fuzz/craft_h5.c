/* Damaged variants of a granwave HDF5 file, for the fuzz corpus (tests/fuzz/README.md):
     craft <file> <object> <name> <kind>
   kind: arr3     attribute object@name := three doubles
         arrstr   attribute := 64 strings
         str      attribute := the string "abc"
         big      attribute := 1e300
         setd     every value of dataset object/name := 1e300
         del      delete the link <object>
         unstored dataset <object> := <name> doubles never written (no storage) */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
int main(int argc, char** argv) {
  hid_t f = H5Fopen(argv[1], H5F_ACC_RDWR, H5P_DEFAULT);
  const char *obj = argv[2], *name = argv[3], *kind = argv[4];
  if (!strcmp(kind, "unstored")) {
    H5Ldelete(f, obj, H5P_DEFAULT);
    hsize_t dims[1] = {strtoull(name, 0, 10)};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(f, obj, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d); H5Sclose(sp); H5Fclose(f);
    return d < 0;
  }
  if (!strcmp(kind, "del")) { H5Ldelete(f, obj, H5P_DEFAULT); H5Fclose(f); return 0; }
  if (!strcmp(kind, "setd")) { /* every value of dataset obj/name := 1e300 */
    char full[256]; snprintf(full, sizeof full, "%s/%s", obj, name);
    hid_t d = H5Dopen2(f, full, H5P_DEFAULT), sp = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(sp); double v[4096];
    for (int i = 0; i < 4096; ++i) v[i] = 1e300;
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    H5Sclose(sp); H5Dclose(d); H5Fclose(f); return n > 4096;
  }
  if (H5Aexists_by_name(f, obj, name, H5P_DEFAULT) > 0) H5Adelete_by_name(f, obj, name, H5P_DEFAULT);
  hid_t a, s, t;
  if (!strcmp(kind, "arr3")) {
    hsize_t d[1] = {3}; double v[3] = {5, 5, 5};
    s = H5Screate_simple(1, d, NULL);
    a = H5Acreate_by_name(f, obj, name, H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, v);
  } else if (!strcmp(kind, "arrstr")) {
    hsize_t d[1] = {64};
    s = H5Screate_simple(1, d, NULL);
    t = H5Tcopy(H5T_C_S1); H5Tset_size(t, 8);
    char buf[64 * 8]; memset(buf, 'x', sizeof buf);
    a = H5Acreate_by_name(f, obj, name, t, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, buf);
  } else if (!strcmp(kind, "str")) {
    s = H5Screate(H5S_SCALAR); t = H5Tcopy(H5T_C_S1); H5Tset_size(t, 3);
    a = H5Acreate_by_name(f, obj, name, t, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, "abc");
  } else {
    double v = 1e300; s = H5Screate(H5S_SCALAR);
    a = H5Acreate_by_name(f, obj, name, H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  }
  H5Aclose(a); H5Sclose(s); H5Fclose(f);
  return 0;
}
