//! The hand-written PNG encoder, decoded by the `png` crate (an independent decoder that
//! checks every chunk's CRC and the zlib stream's Adler-32).

use suspension_plot::{encode_png, PlotError};

fn decode(file: &[u8]) -> (png::OutputInfo, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(file))
        .read_info()
        .expect("a valid PNG header");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a bounded size")];
    let info = reader.next_frame(&mut pixels).expect("valid image data");
    pixels.truncate(info.buffer_size());
    (info, pixels)
}

#[test]
fn an_image_over_several_stored_blocks_decodes_to_its_pixels() {
    // 300 × 200 RGB: 180 200 bytes of rows, so three stored deflate blocks.
    let (w, h) = (300u32, 200u32);
    let mut rgb = vec![255u8; (3 * w * h) as usize];
    // A black diagonal and a blue row, where a "curve" would be.
    for x in 0..w {
        let y = x * (h - 1) / (w - 1);
        let i = (3 * (y * w + x)) as usize;
        rgb[i..i + 3].copy_from_slice(&[0, 0, 0]);
        let j = (3 * (50 * w + x)) as usize;
        rgb[j..j + 3].copy_from_slice(&[0x00, 0x72, 0xb2]);
    }
    let file = encode_png(w, h, &rgb).unwrap();
    let (info, pixels) = decode(&file);
    assert_eq!((info.width, info.height), (w, h));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    assert_eq!(pixels, rgb);
    // Deterministic bytes.
    assert_eq!(encode_png(w, h, &rgb).unwrap(), file);
}

#[test]
fn tiny_and_wide_images_decode_too() {
    for (w, h) in [(1u32, 1u32), (20_000, 1), (1, 300)] {
        let rgb: Vec<u8> = (0..3 * w as usize * h as usize)
            .map(|i| (i % 251) as u8)
            .collect();
        let (info, pixels) = decode(&encode_png(w, h, &rgb).unwrap());
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(pixels, rgb, "{w} × {h}");
    }
    assert!(matches!(
        encode_png(2, 2, &[0; 3]),
        Err(PlotError::InvalidSize { .. })
    ));
}
