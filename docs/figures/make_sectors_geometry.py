# SPDX-License-Identifier: Apache-2.0
# Draws docs/figures/sectors_geometry.png (docs/SECTORS.md: side view of the free-space
# geometry). Run: /usr/bin/python3 docs/figures/make_sectors_geometry.py (needs Pillow).
import os
import math
from PIL import Image, ImageDraw, ImageFont
S=2  # supersample
W,H=960,440
img=Image.new('RGB',(W*S,H*S),'white'); d=ImageDraw.Draw(img)
F=lambda sz: ImageFont.truetype('/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf', sz*S)
f12,f13,f15=F(12),F(13),F(15)
fx=lambda x:(110+x*125)*S
fz=lambda z:(330-z*130)*S
def line(a,b,c,w=2,dash=None):
    if dash is None: d.line([a,b],fill=c,width=w*S); return
    L=math.dist(a,b); n=int(L/(dash*S*2))+1
    for i in range(n):
        t0=i*2*dash*S/L; t1=min(1,(i*2+1)*dash*S/L)
        if t0>=1: break
        d.line([(a[0]+(b[0]-a[0])*t0,a[1]+(b[1]-a[1])*t0),(a[0]+(b[0]-a[0])*t1,a[1]+(b[1]-a[1])*t1)],fill=c,width=w*S)
def text(x,y,s,c='black',f=None,anchor='la'): d.text((x,y),s,fill=c,font=f or f13,anchor=anchor)
def arrow(a,b,c):
    line(a,b,c,1)
    for p,q in ((a,b),(b,a)):
        ang=math.atan2(q[1]-p[1],q[0]-p[0]); L=8*S
        d.polygon([q,(q[0]-L*math.cos(ang-0.35),q[1]-L*math.sin(ang-0.35)),(q[0]-L*math.cos(ang+0.35),q[1]-L*math.sin(ang+0.35))],fill=c)
h=1.0; rb=2.7; box=2.95; wall=6.2
green,orange,blue,red,grey=(34,150,90),(230,120,0),(40,90,200),(200,40,40),(140,140,140)
line((20*S,fz(0)),((W-20)*S,fz(0)),green,4)
# body and mast
d.rectangle([fx(-0.3),fz(0.35),fx(0.3),fz(0)],fill=(200,200,200),outline=(100,100,100))
text(fx(-0.25),fz(0.3),'body',f=f12)
line((fx(0),fz(0.35)),(fx(0),fz(h)),(100,100,100),3)
d.ellipse([fx(0)-7*S,fz(h)-7*S,fx(0)+7*S,fz(h)+7*S],fill=blue)
text(fx(0)+10*S,fz(h)-26*S,'camera',blue)
arrow((fx(-0.45),fz(0)),(fx(-0.45),fz(h)),'black'); text(fx(-0.5),fz(h/2),'h',anchor='rm')
# horizon
line((fx(0),fz(h)),((W-20)*S,fz(h)),grey,1,6)
text(fx(wall)-8*S,fz(h)-18*S,'horizon: a floor run reaching it = free (to max_range)',grey,f12,'ra')
# self mask ray
line((fx(0),fz(h)),(fx(0.46),fz(0)),grey,1,3)
text(20*S,fz(0)+90*S,'grey dashed: the self mask (an image, or rays steeper than self_mask_depression): neither floor nor obstacle; the floor run starts above it',grey,f12)
# obstacle, wall
d.rectangle([fx(box),fz(0.8),fx(box+0.5),fz(0)],fill=(220,90,90))
text(fx(box),fz(0.8)-18*S,'obstacle',red)
d.rectangle([fx(wall),fz(1.75),fx(wall)+14*S,fz(0)],fill=grey)
# exact floor depth
line((fx(0),fz(h)),(fx(1.25),fz(0)),green,2)
text(fx(0.3),fz(0)+8*S,'floor sample: exact depth h / sin θ',green,f12)
# boundary ray
line((fx(0),fz(h)),(fx(rb),fz(0)),orange,2)
line((fx(0),fz(h)),(fx(box),fz(0)),orange,1,3)
d.ellipse([fx(rb)-5*S,fz(0)-5*S,fx(rb)+5*S,fz(0)+5*S],fill=orange)
text(fx(rb)+6*S,fz(0)+8*S,'highest floor pixel',orange,f12)
R=80*S; th=math.degrees(math.atan2(h,rb))
d.arc([fx(0)-R,fz(h)-R,fx(0)+R,fz(h)+R],0,th,fill=orange,width=2*S)
text(fx(0)+R+4*S,fz(h)+4*S,'θ',orange,f13)
arrow((fx(0),fz(0)+34*S),(fx(rb),fz(0)+34*S),orange)
text(fx(rb/2),fz(0)+39*S,'r_b = h / tan θ (the pixel above gives r_next)',orange,f12,'ma')
# depth ray to obstacle
line((fx(0),fz(h)),(fx(box),fz(0.45)),blue,2)
text(fx(0.9),fz(1.32),'blue: s · predicted depth along the ray → obstacle point at range r_d',blue,f12)
arrow((fx(0),fz(0)+64*S),(fx(box),fz(0)+64*S),blue)
text(fx(box/2),fz(0)+69*S,'r_d',blue,f12,'ma')
text(20*S,14*S,'Side view: floor-boundary range, depth scale from the floor, and fusion',f=f15)
text(20*S,36*S,'s = median of (h / sin θ) / predicted depth over floor samples;  obstacle at min(r_d, r_next) if r_d / r_b in [1/1.5, 1.5], else unknown',f=f12)
img=img.resize((W,H),Image.LANCZOS)
img.save(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'sectors_geometry.png'), optimize=True)
