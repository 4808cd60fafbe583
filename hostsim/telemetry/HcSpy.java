// HcSpy: lcm-spy (lcm.spy.Spy of Debian's liblcm-java 1.4) with one race fixed and, optionally,
// its channel table written to a file for headless checks. `make spy` and spy-check.sh run it.
//
//   java -cp lcm.jar:jchart2d.jar:TYPES.jar:DIR lcm.spy.HcSpy [--lcm-url=URL] [--counts FILE]
//
// The race: Spy.createViewer publishes a channel's decoded view (ChannelData.viewer) before the
// view is placed in its window, and the receive thread hands every message to that view, whose
// setObject asks for its window (SwingUtilities.getWindowAncestor, null until then): the
// NullPointerException is counted in the "Undecodable" column. So opening a view while a
// channel runs at 1 kHz counted 10-85 messages "undecodable" that every decoder reads (lcm2csv,
// lcm-spy's own classes in this file's check). createViewer below builds the same view and
// publishes it only once it is in its window.
//
// --counts FILE: every 0.2 s (and at exit) FILE is replaced by one line per channel,
//   CHANNEL received N undecodable M type NAME
// (the viewer's columns: ChannelData.nreceived, .nerrors, .cls), and every message is also
// decoded here the way lcm-spy does (the class whose LCM_FINGERPRINT is its first 8 bytes, by
// its DataInput constructor): a failure is printed on stderr as "hcspy: CHANNEL: ...", so a
// count above 0 comes with its reason.
package lcm.spy;

import java.awt.BorderLayout;
import java.io.DataInput;
import java.io.File;
import java.io.FileOutputStream;
import java.io.IOException;
import java.io.PrintStream;
import java.util.ArrayList;

import javax.swing.JFrame;
import javax.swing.JScrollPane;

import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;

public class HcSpy extends Spy {
    public HcSpy(String url) throws IOException {
        super(url);
    }

    /** Spy.createViewer's view (layout, sizes, first object), published once in its window. */
    @Override
    void createViewer(ChannelData cd) {
        if (cd.viewerFrame != null && !cd.viewerFrame.isVisible()) {
            cd.viewerFrame.dispose();
            cd.viewer = null;
        }
        if (cd.viewer != null) {
            cd.viewerFrame.setVisible(true);
            return;
        }
        JFrame frame = new JFrame(cd.name);
        ObjectPanel view = new ObjectPanel(cd.name, chartData);
        frame.setLayout(new BorderLayout());
        JScrollPane scroll = new JScrollPane(view);
        scroll.getVerticalScrollBar().setUnitIncrement(16);
        view.setViewport(scroll.getViewport());
        frame.add(scroll, BorderLayout.CENTER);
        view.setObject(cd.last, cd.last_utime);
        frame.setSize(650, 400);
        frame.setLocationByPlatform(true);
        cd.viewerFrame = frame;
        cd.viewer = view;
        frame.setVisible(true);
    }

    private static void writeCounts(File out, ArrayList<ChannelData> list) throws IOException {
        File tmp = new File(out.getPath() + ".tmp");
        try (PrintStream ps = new PrintStream(new FileOutputStream(tmp))) {
            synchronized (list) {
                for (ChannelData cd : list)
                    ps.printf("%s received %d undecodable %d type %s%n", cd.name, cd.nreceived,
                              cd.nerrors, cd.cls == null ? "-" : cd.cls.getSimpleName());
            }
        }
        if (!tmp.renameTo(out)) throw new IOException("cannot replace " + out);
    }

    /** Decodes every message as lcm-spy does; prints what does not decode. */
    private static void checkDecoding(LCM lcm, LCMTypeDatabase types) {
        lcm.subscribe(".*", new LCMSubscriber() {
            @Override
            public void messageReceived(LCM l, String channel, LCMDataInputStream ins) {
                if (channel.equals("LCM_SELF_TEST")) return;  // LCM's own probe, untyped
                try {
                    long fp = ins.available() >= 8 ? ins.readLong() : -1;
                    ins.reset();
                    Class<?> c = types.getClassByFingerprint(fp);
                    if (c == null) {
                        System.err.printf("hcspy: %s: no type with fingerprint %016x%n", channel, fp);
                        return;
                    }
                    c.getConstructor(DataInput.class).newInstance(ins);
                } catch (ReflectiveOperationException | IOException ex) {
                    Throwable t = ex.getCause() != null ? ex.getCause() : ex;
                    System.err.printf("hcspy: %s: does not decode: %s%n", channel, t);
                }
            }
        });
    }

    public static void main(String[] args) {
        String url = null, counts = null;
        for (int i = 0; i < args.length; i++) {
            if (args[i].startsWith("--lcm-url=")) url = args[i].substring("--lcm-url=".length());
            else if (args[i].equals("--counts") && i + 1 < args.length) counts = args[++i];
            else {
                System.err.println("usage: lcm.spy.HcSpy [--lcm-url=URL] [--counts FILE]");
                System.exit(2);
            }
        }
        try {
            HcSpy spy = new HcSpy(url);
            if (counts != null) writeCountsForever(spy, new File(counts));
        } catch (IOException | InterruptedException e) {
            System.err.println("hcspy: " + e);
            System.exit(1);
        }
    }

    private static void writeCountsForever(HcSpy spy, File out) throws IOException, InterruptedException {
        final ArrayList<ChannelData> list = spy.channelList;
        checkDecoding(spy.lcm, spy.handlers);
        Runtime.getRuntime().addShutdownHook(new Thread(() -> {
            try {
                writeCounts(out, list);
            } catch (IOException e) {
                System.err.println("hcspy: " + e);
            }
        }));
        for (;;) {
            writeCounts(out, list);
            Thread.sleep(200);
        }
    }
}
