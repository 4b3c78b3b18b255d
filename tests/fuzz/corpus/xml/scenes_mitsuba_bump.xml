<!-- A bump-mapped floor (the marble image as heights) under a grazing area light: Mitsuba 3
     XML, rendered alike by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py). $spp,
     $width and $height may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.4, 2.2" target="0, 0, 0" up="0, 1, 0"/>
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
    <emitter type="constant"><rgb name="radiance" value="0.1, 0.1, 0.1"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="90"/><translate x="-2" y="0.4"/></transform>
        <emitter type="area"><rgb name="radiance" value="20, 20, 20"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1.5"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="../textures/Marble006_1K-JPG_Color.jpg"/>
                <boolean name="raw" value="true"/>
            </texture>
            <float name="scale" value="0.003"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf>
        </bsdf>
    </shape>
</scene>
