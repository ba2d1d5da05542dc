-----BEGIN PGP SIGNED MESSAGE-----
Hash: SHA512

Format: 3.0 (quilt)
Source: qhull
Binary: libqhull8.0, libqhull-r8.0, libqhullcpp8.0, libqhull-dev, libqhull-doc, qhull-bin
Architecture: any all
Version: 2020.2-5
Maintainer: Debian Science Maintainers <debian-science-maintainers@alioth-lists.debian.net>
Uploaders: Barak A. Pearlmutter <bap@debian.org>, Timo Röhling <roehling@debian.org>
Homepage: https://www.qhull.org
Standards-Version: 4.6.1
Vcs-Browser: https://salsa.debian.org/science-team/qhull
Vcs-Git: https://salsa.debian.org/science-team/qhull.git
Testsuite: autopkgtest
Testsuite-Triggers: c++-compiler, c-compiler, cmake, g++, gcc, pkg-config
Build-Depends: debhelper-compat (= 13), cmake, pkg-kde-tools
Package-List:
 libqhull-dev deb libdevel optional arch=any
 libqhull-doc deb doc optional arch=all
 libqhull-r8.0 deb libs optional arch=any
 libqhull8.0 deb libs optional arch=any
 libqhullcpp8.0 deb libs optional arch=any
 qhull-bin deb math optional arch=any
Checksums-Sha1:
 2dbc240919560ac008a92363984754a70677b353 1298874 qhull_2020.2.orig.tar.gz
 3810a2487b9d00bf68e10902d5c22b63c969d326 18600 qhull_2020.2-5.debian.tar.xz
Checksums-Sha256:
 b5c2d7eb833278881b952c8a52d20179eab87766b00b865000469a45c1838b7e 1298874 qhull_2020.2.orig.tar.gz
 7b37b8465267743d2302374bdc73f50db79b9bc270b4fe89b71b00fa88c4a8ad 18600 qhull_2020.2-5.debian.tar.xz
Files:
 295f7332269a38279478f555cc185296 1298874 qhull_2020.2.orig.tar.gz
 5983f31ee6b4775bb56b568be2802fb5 18600 qhull_2020.2-5.debian.tar.xz

-----BEGIN PGP SIGNATURE-----

iQHIBAEBCgAyFiEEJvtDgpxjkjCIVtam+C8H+466LVkFAmK/UzwUHHJvZWhsaW5n
QGRlYmlhbi5vcmcACgkQ+C8H+466LVniwAwAz+R74T71h9A8wuEJxI2QeHCOL6l8
1vZQq2IPV/s5v1cLX+YThdUZ+7uAWYzAVbhTU3/MZE3LATXJ2mU/CDRhnjAWoEZz
4GP9CeEJtv3o94Y8SfYOYlMO7l96E/8dYv1E0tsKskTWqXLZB+7p+bHrkk3H8rrt
Btm66G5rdnBh+H6CJx2QkLHB1mL3KJ+mmKo6hRov7/Gkz+VXiNkF1kWGtmIJmEQl
6HBGMG38X7ontU+4JEpszuHDeO5XICFE4o02nX6KSXLcCoeeCXooew80E/GtaaJJ
o0U4KjbRCAfqkEOhfGb18gQN7f9gNLN/gsFbcgp/tx9b0gXiYf29oDfyDZF6pRhk
zEK7ZVlJAqvkv6t6iGcY9ktulxaZXpFbY7g5j073UQRwRZ0Qgvsf2cHRf1TrZ/ON
jIaMgg44RQ/r3KNOuKY2CCLP6f7hJJ+4ELOgFQW+Mr2/aNsns54i0oAZQ7+IELsz
GC6yh7Au7MDPP49Juup07Xatk27PvcJrNqY6
=eU3C
-----END PGP SIGNATURE-----
