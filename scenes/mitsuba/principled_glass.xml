<!-- Mitsuba 3's principled BSDF transmissive: a cube of spec_trans 0.9 and roughness 0.2
     (raised 1 cm off the floor: a face in the floor's plane is resolved differently by the
     two renderers) beside a rough dielectric, an isotropic metal and a clearcoated sphere
     with sheen and tint, which reflect it. (An anisotropic sphere would lay its highlights
     along Mitsuba's own sphere tangents, which musa's sphere does not share.) Mitsuba 3 XML,
     rendered alike by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py). $spp, $width
     and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="7"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="0.5, 0.5, 1.3" target="0, 0.3, -0.6" up="0, 1, 0"/>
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
    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><translate z="-1"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.45" y="0.2" z="-0.7"/>
        <float name="radius" value="0.2"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.8, 0.3, 0.2"/>
            <float name="roughness" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.2" z="-0.8"/>
        <float name="radius" value="0.2"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.7, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.3"/>

        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.45" y="0.2" z="-0.7"/>
        <float name="radius" value="0.2"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.2, 0.4, 0.8"/>
            <float name="roughness" value="0.6"/>
            <float name="clearcoat" value="1"/>
            <float name="clearcoat_gloss" value="0.8"/>
            <float name="sheen" value="0.8"/>
            <float name="spec_tint" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.12"/><rotate y="1" angle="30"/><translate x="0.2" y="0.13" z="-0.35"/></transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.9, 0.9"/>
            <float name="roughness" value="0.2"/>
            <float name="spec_trans" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.75"/><rotate x="1" angle="90"/><translate x="0.3" y="2.5" z="0.6"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 6, 6"/></emitter>
        <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
    </shape>
</scene>
