"""Tiny drone photos for the eigrot.io tests and benchmark: real JPEG / TIFF files whose
EXIF GPS IFD and DJI XMP packet carry what a DJI drone writes (written with Pillow)."""

from __future__ import annotations

from fractions import Fraction

XMP_TEMPLATE = (
    '<?xpacket begin="\ufeff" id="W5M0MpCehiHzreSzNTczkc9d"?>'
    '<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
    'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
    '<rdf:Description rdf:about="DJI Meta Data" '
    'xmlns:drone-dji="http://www.dji.com/drone-dji/1.0/" {attrs}/>'
    '</rdf:RDF></x:xmpmeta><?xpacket end="w"?>'
)


def dms(deg: float) -> tuple[Fraction, Fraction, Fraction]:
    """Degrees as EXIF's degrees, minutes, seconds rationals (seconds to 1e-4)."""
    d = int(abs(deg))
    m = int((abs(deg) - d) * 60)
    s = round(((abs(deg) - d) * 60 - m) * 60, 4)
    return Fraction(d), Fraction(m), Fraction(s).limit_denominator(10000)


def dji_xmp(gimbal=None, flight=None, absolute_altitude=None) -> bytes:
    attrs = []
    if absolute_altitude is not None:
        attrs.append(f'drone-dji:AbsoluteAltitude="{absolute_altitude:+.3f}"')
    if gimbal is not None:
        for k, v in zip(("Yaw", "Pitch", "Roll"), gimbal):
            attrs.append(f'drone-dji:Gimbal{k}Degree="{v:+.2f}"')
    if flight is not None:
        for k, v in zip(("Yaw", "Pitch", "Roll"), flight):
            attrs.append(f'drone-dji:Flight{k}Degree="{v:+.2f}"')
    return XMP_TEMPLATE.format(attrs=" ".join(attrs)).encode("utf-8")


def make_photo(path, *, lat=None, lon=None, alt=None, lat_dms=None, lon_dms=None,
               gimbal=None, flight=None, absolute_altitude=None, fmt="JPEG",
               size=(8, 6)) -> None:
    """Write a tiny photo with EXIF GPS (lat / lon in degrees, or as d, m, s) and DJI XMP."""
    from PIL import Image

    im = Image.new("RGB", size, (90, 120, 60))
    exif = Image.Exif()
    if lat is not None or lat_dms is not None:
        la = lat_dms if lat_dms is not None else dms(lat)
        lo = lon_dms if lon_dms is not None else dms(lon)
        south = (lat is not None and lat < 0)
        west = (lon is not None and lon < 0)
        gps = {0: b"\x02\x03\x00\x00", 1: "S" if south else "N",
               2: tuple(float(x) for x in la), 3: "W" if west else "E",
               4: tuple(float(x) for x in lo)}
        if alt is not None:
            gps[5] = b"\x01" if alt < 0 else b"\x00"
            gps[6] = float(abs(alt))
        exif[0x8825] = gps
    kw = {"exif": exif}
    if gimbal is not None or flight is not None:
        packet = dji_xmp(gimbal, flight, absolute_altitude)
        if fmt == "JPEG":
            kw["xmp"] = packet
        else:  # TIFF: the XMP packet is tag 700 (XMLPacket) of the image's IFD
            kw["tiffinfo"] = {700: packet}
    if fmt != "JPEG" and 0x8825 in exif:
        # Pillow writes a TIFF's GPS IFD only from an Exif that was loaded from bytes
        loaded = Image.Exif()
        loaded.load(exif.tobytes())
        info = kw.pop("tiffinfo", {})
        for k, v in info.items():
            loaded[k] = v
        kw["exif"] = loaded
    im.save(path, fmt, **kw)
