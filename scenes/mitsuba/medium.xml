<!-- A box of homogeneous haze (a forward-scattering phase function) and a box of the
     heterogeneous cloud (a gridvolume .vol), both bounded by null BSDFs, on a floor under an
     area light: Mitsuba 3 XML, rendered alike by Mitsuba 3 and musa
     (python/tests/test_against_mitsuba.py). $spp, $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="volpath">
        <integer name="max_depth" value="64"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 3.5" target="0, 0.45, 0" up="0, 1, 0"/>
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
    <emitter type="constant"><rgb name="radiance" value="0.2, 0.25, 0.3"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.7"/><rotate x="1" angle="90"/><translate y="2.6"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 8, 8"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
    </shape>
    <medium type="homogeneous" id="haze">
        <rgb name="albedo" value="0.9, 0.8, 0.7"/>
        <float name="sigma_t" value="2"/>
        <phase type="hg"><float name="g" value="0.5"/></phase>
    </medium>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><translate x="-0.6" y="0.45"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="haze"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.45"/><translate x="0.6" y="0.5"/></transform>
        <bsdf type="null"/>
        <medium type="heterogeneous" name="interior">
            <float name="albedo" value="0.85"/>
            <float name="scale" value="12"/>
            <volume type="gridvolume" name="sigma_t">
                <string name="filename" value="../media/cloud.vol"/>
                <transform name="to_world"><scale value="0.9"/><translate x="0.15" y="0.05" z="-0.45"/></transform>
            </volume>
        </medium>
    </shape>
</scene>
