<!-- Mitsuba 3's materials as musa maps them: smooth and rough glass, a silver mirror, rough
     plastic and a two-sided checkerboard floor, under a uniform sky and a point light.
     Rendered alike by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="160"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 5" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.4, 0.45, 0.5"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="1" y="4" z="2"/>
        <rgb name="intensity" value="12, 12, 12"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <texture type="checkerboard" name="reflectance">
                    <rgb name="color0" value="0.2"/>
                    <rgb name="color1" value="0.7"/>
                    <transform name="to_uv">
                        <scale value="8"/>
                    </transform>
                </texture>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.65" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.55" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric">
            <float name="alpha" value="0.2"/>
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.55" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="Ag"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.65" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.5, 0.2"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
</scene>
